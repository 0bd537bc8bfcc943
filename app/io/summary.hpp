// summary.json, compare.json and the other JSON reports: the library
// versions every report names and an atomic write.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace trayseg {

// Library versions as "name": "version" pairs.
std::vector<std::pair<std::string, std::string>> library_versions();
// The same as a JSON object.
nlohmann::ordered_json versions_json();

// Writes FILE.tmp, then renames it to FILE: a reader never sees half a file.
// Throws std::runtime_error naming the file when the write fails.
void write_json_atomically(const std::filesystem::path& file, const nlohmann::ordered_json& j);

// What identifies a study's inputs in the JSON state of its folder (sweep.json,
// accuracy.json), so that the same command on the same folder continues it:
// {"scenario": the file as given, "scenario_text": its text ("" if it cannot
// be read), "set": the --set items}. Callers add their own keys.
nlohmann::ordered_json input_identity(const std::string& scenario_file, const std::vector<std::string>& overrides);

// Writes text to FILE, checking the write; throws std::runtime_error naming it.
void write_text_file(const std::filesystem::path& file, const std::string& text);

}  // namespace trayseg
