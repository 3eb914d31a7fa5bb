// Strict, validating reads of a configuration. Every key is looked up through a Section, which knows its
// key path; a wrong type, a missing required key, a value out of range and a key nobody asked for are each
// recorded as a Problem naming file, line, key and value. Reading goes on after a problem (a safe stand-in
// value is returned), so that all errors of a file are reported at once by throw_if_any().
#pragma once
#include <Eigen/Core>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "towsim/config/error.hpp"
#include "towsim/config/source.hpp"

namespace towsim::config {

struct Limits {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  static Limits any() { return {}; }
  static Limits positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Limits non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Limits closed(double a, double b) { return {a, b, false, false}; }
  static Limits open_above(double a, double b) { return {a, b, false, true}; }
  static Limits open(double a, double b) { return {a, b, true, true}; }
  bool contains(double v) const;
  std::string describe() const;
  double safe_value() const;
};

class Section;

class Reader {
 public:
  explicit Reader(const Source& source) : source_(source) {}
  Section root();
  void add(const std::string& key_path, const YAML::Node& at, const std::string& value, const std::string& message,
           bool infeasible = false);
  bool ok() const { return problems_.empty(); }
  std::size_t problem_count() const { return problems_.size(); }
  void throw_if_any() const;
  const Source& source() const { return source_; }

 private:
  const Source& source_;
  std::vector<Problem> problems_;
};

class Section {
 public:
  Section(Reader& reader, YAML::Node node, std::string path);
  const std::string& path() const { return path_; }
  /// Problems found so far in the whole file (to tell whether this section's values read cleanly).
  std::size_t problem_count() const;
  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool has(const std::string& key) const;
  /// The line (1-based) of `key` in its file; 0 when the key is not there or came without a mark.
  int line_of(const std::string& key) const;
  /// The keys of this mapping, in file order (for sections whose keys are names, such as foils).
  std::vector<std::string> keys() const;

  double number(const std::string& key, Limits lim = {});
  double number(const std::string& key, double fallback, Limits lim);
  long integer(const std::string& key, long lo, long hi);
  long integer(const std::string& key, long fallback, long lo, long hi);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key);
  /// A file name, relative to the directory of the file that holds the key (to the working directory for
  /// a --set override); "" when missing (and recorded).
  std::string file_path(const std::string& key);
  std::string choice(const std::string& key, const std::vector<std::string>& allowed);
  std::string choice(const std::string& key, const std::vector<std::string>& allowed, const std::string& fallback);
  Eigen::Vector3d vec3(const std::string& key);
  Eigen::Vector3d vec3(const std::string& key, const Eigen::Vector3d& fallback);
  std::vector<double> numbers(const std::string& key, Limits lim = {}, std::size_t min_count = 1);
  Section sub(const std::string& key);                     // required mapping
  std::optional<Section> optional_sub(const std::string& key);
  std::vector<Section> list(const std::string& key);       // required, non-empty sequence of mappings

  // Records one problem at this key (for cross-checks done by the loader).
  void problem(const std::string& key, const std::string& message);
  // Records a set point at this key that no physical state can reach (ConfigError::infeasible).
  void infeasible(const std::string& key, const std::string& message);
  // Marks `key` as read without reading it (a key whose presence alone is the problem).
  void read_past(const std::string& key) { used_.insert(key); }
  // Records every key of this mapping that was never read. Call once all keys are read.
  void finish();

 private:
  Reader* reader_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
  YAML::Node get(const std::string& key);
  void missing(const std::string& key, const std::string& what);
  std::optional<double> scalar_number(const YAML::Node& n, const std::string& key, Limits lim);
};

}  // namespace towsim::config
