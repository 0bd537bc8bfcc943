// Numbers as text for messages, reports and tables: the one printf-style
// helper the commands share.
#pragma once

#include <cstdio>
#include <string>

namespace trayseg {

// v printed with a printf conversion for one double, e.g. "%.3g", "%.2e".
inline std::string format_number(double v, const char* printf_format = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, printf_format, v);
  return buf;
}

}  // namespace trayseg
