#include "app/io/output_folder.hpp"

#include "app/io/checkpoint.hpp"

#include <iostream>
#include <system_error>

namespace trayseg {

namespace fs = std::filesystem;

Scenario load_for_output(const std::string& file, const std::vector<std::string>& overrides, const fs::path& out,
                         bool force, bool out_given, const ResourceOptions& resources) {
  std::vector<std::string> warnings, notes, cost_warnings;
  Scenario s = load_scenario(file, overrides, &warnings);
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  check_resources(s, resources, &notes, &cost_warnings);
  check_output_folder(out, force, out_given);
  for (const auto& n : notes) std::cerr << "note: " << n << "\n";
  for (const auto& w : cost_warnings) std::cerr << "warning: " << w << "\n";
  return s;
}

void check_output_folder(const fs::path& out, bool force, bool out_given) {
  // The folder as the user knows it: the --out they gave, or the command's default.
  const std::string name = (out_given ? "--out " : "the default output folder ") + out.string();
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out)) && !force)
    throw ScenarioError(name + ": exists and is not an empty folder; choose another" +
                        (out_given ? "" : " with --out") + " or pass --force");
  if (fs::exists(out) && !fs::is_directory(out))
    throw ScenarioError(name + ": exists and is not a folder" + (out_given ? "" : "; choose another with --out"));
  if (!fs::exists(out)) {
    // Whether it can be made: make it, then remove what was made (the
    // outermost folder that was missing, and so everything in it).
    fs::path top = fs::absolute(out).lexically_normal();
    if (top.filename().empty()) top = top.parent_path();  // a trailing '/'
    while (top.has_parent_path() && top.parent_path() != top && !fs::exists(top.parent_path()))
      top = top.parent_path();
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw ScenarioError(name + ": the folder cannot be made (" + ec.message() + ")");
    fs::remove_all(top, ec);
  }
}

void remove_stale_run_files(const fs::path& out) {
  for (const char* f : {kCheckpointFile, kCheckpointPrevFile, "checkpoint.bin.tmp", "checkpoint.prev.bin.tmp",
                        "checkpoint.refused.bin", "failure_state.lammpstrj", "summary.json.tmp", "video.mp4",
                        "render.mp4", "last_frame.png", "analysis.csv", "analysis.json", "g_r.csv",
                        "interface_spectrum.csv"})
    fs::remove(out / f);
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    const std::string ext = e.path().extension().string();
    if ((name.rfind("video_part", 0) == 0 && ext == ".mp4") || (name.rfind("snapshot_", 0) == 0 && ext == ".png"))
      stale.push_back(e.path());
  }
  for (const fs::path& f : stale) fs::remove(f);  // not while iterating the folder
}

}  // namespace trayseg
