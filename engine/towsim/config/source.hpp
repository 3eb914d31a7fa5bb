// A YAML configuration as loaded from disk: includes resolved, `--set key.path=value` overrides applied,
// and for every key path the file it came from, so that every validation error can name file and line.
//
// Includes: a mapping that holds `include: relative/path.yaml` takes the included file's mapping as its
// base; the mapping's own keys override it (mappings merge recursively, anything else replaces).
#pragma once
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>
#include <yaml-cpp/yaml.h>

namespace towsim::config {

/// Largest configuration, study or include file read (bytes).
constexpr std::size_t kMaxConfigBytes = 4 * 1024 * 1024;

/// The text of a configuration, study or include file: a regular file of at most kMaxConfigBytes, or a
/// ConfigError naming `referrer` (the file that asked for it), the `line` of `key` there (0: none) and the path.
std::string read_config_file(const std::string& path, const std::string& referrer, const std::string& key,
                             int line = 0);

class Source {
 public:
  static Source from_file(const std::string& path, const std::vector<std::string>& overrides = {});
  static Source from_string(const std::string& text, const std::string& name,
                            const std::vector<std::string>& overrides = {});

  /// A deep copy with more `--set` overrides applied (this one is left unchanged).
  Source with_overrides(const std::vector<std::string>& overrides) const;

  const YAML::Node& root() const { return root_; }
  const std::string& name() const { return name_; }
  // The file a key path ("cable.diameter_m") came from: the longest recorded prefix wins.
  std::string file_of(const std::string& key_path) const;
  // The resolved configuration (includes merged, overrides applied) as YAML text.
  std::string resolved_text() const;
  // The line (1-based) of a key path in its file as parsed: the longest recorded prefix's, 0 for none.
  // Nodes of a copy made by with_overrides carry no marks of their own (YAML::Clone drops them), so its
  // readers take the lines from here.
  int line_of(const std::string& key_path) const;
  /// The file a key path came from (as file_of) and the line there of the key path or of its longest
  /// prefix recorded in that file (0: none): file and line always belong together.
  std::pair<std::string, int> origin(const std::string& key_path) const;
  bool marks_lost() const { return marks_lost_; }
  /// The calibration file (`calibration:`) that gave a key path its value, or "" when none did (the value
  /// is an estimate, or a file or override after the calibration replaced it).
  std::string calibrated_by(const std::string& key_path) const;
  /// The outermost mapping on a key path's way that no file had and an override made (its key path), with
  /// the override that made it ("key=value"); empty strings when the path runs through no such mapping.
  std::pair<std::string, std::string> made_by_override(const std::string& key_path) const;

 private:
  YAML::Node root_;
  std::string name_;
  std::map<std::string, std::string> file_of_path_;
  std::map<std::string, int> line_of_path_;
  std::set<std::string> calibration_files_;
  std::map<std::string, std::string> made_by_;  ///< mapping made by an override -> the override
  bool marks_lost_ = false;
  void apply_override(const std::string& assignment);
  void record_lines(const YAML::Node& node, const std::string& path);
};

}  // namespace towsim::config
