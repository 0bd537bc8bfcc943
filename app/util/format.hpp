// Numbers as text for messages, reports and tables: the one printf-style
// helper the commands share.
#pragma once

#include <charconv>
#include <cstdio>
#include <string>

namespace trayseg {

// v printed with a printf conversion for one double, e.g. "%.3g", "%.2e".
inline std::string format_number(double v, const char* printf_format = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, printf_format, v);
  return buf;
}

// The shortest decimal text that reads back as exactly v (std::to_chars'
// shortest round trip), e.g. "6e-06", "0.1", "40", "inf", "nan".
inline std::string exact_number(double v) {
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace trayseg
