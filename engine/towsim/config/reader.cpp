#include "towsim/config/reader.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "towsim/io/decimal.hpp"
#include "towsim/model/number_text.hpp"

namespace towsim::config {

namespace {
std::string scalar_text(const YAML::Node& n) {
  if (!n) return "";
  if (n.IsScalar()) return n.Scalar();
  if (n.IsMap()) return "(mapping)";
  if (n.IsSequence()) return "(sequence)";
  return "(null)";
}
std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace

bool Limits::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Limits::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return std::string("must be in ") + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_open ? ")" : "]");
  if (has_lo) return std::string("must be ") + (lo_open ? "> " : ">= ") + fmt(lo);
  if (has_hi) return std::string("must be ") + (hi_open ? "< " : "<= ") + fmt(hi);
  return "must be a finite number";
}

double Limits::safe_value() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) return 0.5 * (lo + hi);
  if (has_lo) return lo + 1.0;
  if (has_hi) return hi - 1.0;
  return 0.0;
}

Section Reader::root() { return Section(*this, source_.root(), ""); }

void Reader::add(const std::string& key_path, const YAML::Node& at, const std::string& value,
                 const std::string& message, bool infeasible) {
  // A value's own mark is in the file that set it. A mapping's may not be (an included file's keys merge into
  // it), nor are the marks of a copy with overrides: those take the line recorded with the key path's file.
  const auto [file, recorded_line] = source_.origin(key_path);
  const bool own_mark = at && !at.Mark().is_null() && !at.IsMap() && !source_.marks_lost();
  const int line = file == "--set" ? 0 : own_mark ? at.Mark().line + 1 : recorded_line;
  problems_.push_back({file, line, key_path, value, message, infeasible});
}

void Reader::throw_if_any() const {
  if (problems_.empty()) return;
  // The problems of a mapping that an override made, which lacks keys it must have, are one mistake, the
  // override's: a key of a section this configuration does not have (a tow point's speed for a configuration
  // with a tow vehicle), not a list of every key that section would need and what their absence upsets.
  const std::string missing = "required key is missing";
  std::map<std::string, std::string> lacking;  // the made mapping -> its missing keys (direct ones first)
  std::map<std::string, std::vector<std::string>> nested;
  for (const Problem& p : problems_) {
    const std::string section = source_.made_by_override(p.key).first;
    if (section.empty() || p.message.compare(0, missing.size(), missing) != 0) continue;
    const std::string leaf = p.key.size() > section.size() ? p.key.substr(section.size() + 1) : section;
    std::string& list = lacking[section];
    if (leaf.find('.') == std::string::npos) list += (list.empty() ? "" : ", ") + leaf;
    else nested[section].push_back(leaf);
  }
  // A made mapping whose direct keys are all there (the override made them) lacks keys further down.
  for (auto& [section, list] : lacking)
    if (list.empty())
      for (std::size_t k = 0; k < nested[section].size() && k < 8; ++k) list += (k ? ", " : "") + nested[section][k];
  std::vector<Problem> out;
  std::set<std::string> told;
  for (const Problem& p : problems_) {
    const auto [section, assignment] = source_.made_by_override(p.key);
    const auto it = lacking.find(section);
    if (section.empty() || it == lacking.end()) {
      out.push_back(p);
      continue;
    }
    if (!told.insert(section).second) continue;
    const auto eq = assignment.find('=');
    out.push_back({"--set", 0, assignment.substr(0, eq), assignment.substr(eq + 1),
                   "this configuration has no '" + section + "', so setting it makes one, which lacks what '" +
                       section + "' must have (is the key meant for another configuration?); missing: " +
                       it->second});
  }
  throw ConfigError(out);
}

Section::Section(Reader& reader, YAML::Node node, std::string path)
    : reader_(&reader), node_(std::move(node)), path_(std::move(path)) {}

bool Section::has(const std::string& key) const {
  const YAML::Node& map = node_;
  return map.IsMap() && map[key];
}

std::size_t Section::problem_count() const { return reader_->problem_count(); }

int Section::line_of(const std::string& key) const {
  if (reader_->source().marks_lost()) return has(key) ? reader_->source().line_of(key_path(key)) : 0;
  const YAML::Node& map = node_;
  if (!map.IsMap() || !map[key] || map[key].Mark().is_null()) return 0;
  return map[key].Mark().line + 1;
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> out;
  if (node_.IsMap())
    for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

YAML::Node Section::get(const std::string& key) {
  used_.insert(key);
  if (!node_.IsMap()) return YAML::Node();
  const YAML::Node& map = node_;  // const lookup: never inserts the key
  return map[key];
}

void Section::missing(const std::string& key, const std::string& what) {
  // (the line of the section's key in the file the section came from: Reader::add)
  reader_->add(key_path(key), node_, "", "required key is missing (" + what + ")");
}

void Section::problem(const std::string& key, const std::string& message) {
  const bool present = node_.IsMap() && node_[key];
  const YAML::Node n = present ? node_[key] : node_;
  reader_->add(key_path(key), n, present ? scalar_text(n) : "", message);
}

void Section::infeasible(const std::string& key, const std::string& message) {
  const bool present = node_.IsMap() && node_[key];
  const YAML::Node n = present ? node_[key] : node_;
  reader_->add(key_path(key), n, present ? scalar_text(n) : "", message, true);
}

std::optional<double> Section::scalar_number(const YAML::Node& n, const std::string& key, Limits lim) {
  if (!n.IsScalar()) {
    reader_->add(key_path(key), n, scalar_text(n), "must be a number");
    return std::nullopt;
  }
  // strtod, not stod: a tiny value (1e-310) is a number too, and is left to the limits to judge.
  const std::string& text = n.Scalar();
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || std::isspace(static_cast<unsigned char>(text[0]))) {
    reader_->add(key_path(key), n, text, "must be a number");
    return std::nullopt;
  }
  // strtod also reads C's hexadecimal (0x100, 0x1p4), which YAML and the integers here do not take.
  if (text.find_first_of("xX") != std::string::npos) {
    reader_->add(key_path(key), n, text, "must be a decimal number (no hexadecimal)");
    return std::nullopt;
  }
  if (errno == ERANGE && std::isinf(v)) {
    reader_->add(key_path(key), n, text, "is too large for a number (beyond 1.8e308)");
    return std::nullopt;
  }
  if (!std::isfinite(v)) {  // strtod reads "nan" and "inf" too
    reader_->add(key_path(key), n, text, "must be a finite number");
    return std::nullopt;
  }
  if (!lim.contains(v)) {
    reader_->add(key_path(key), n, n.Scalar(), lim.describe());
    return std::nullopt;
  }
  return v;
}

double Section::number(const std::string& key, Limits lim) {
  const YAML::Node n = get(key);
  if (!n) {
    missing(key, "a number");
    return lim.safe_value();
  }
  return scalar_number(n, key, lim).value_or(lim.safe_value());
}

double Section::number(const std::string& key, double fallback, Limits lim) {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  return scalar_number(n, key, lim).value_or(fallback);
}

long Section::integer(const std::string& key, long lo, long hi) {
  const YAML::Node n = get(key);
  if (!n) {
    missing(key, "an integer");
    return lo;
  }
  return integer(key, lo, lo, hi);
}

long Section::integer(const std::string& key, long fallback, long lo, long hi) {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  long v = 0;
  bool good = n.IsScalar();
  if (good) {
    try {
      std::size_t pos = 0;
      v = std::stol(n.Scalar(), &pos);
      good = pos == n.Scalar().size();
    } catch (const std::exception&) {
      good = false;
    }
  }
  // A whole number written as a decimal ("50.0", "5e1": what a table of float factor values, or Python's
  // float64, gives back) is that integer; 2.5, 0x10 and nan are not.
  double d = 0.0;
  if (!good && n.IsScalar() && io::parse_decimal(n.Scalar(), d) && d == std::floor(d) && std::abs(d) <= 9.0e15) {
    v = static_cast<long>(d);
    good = true;
  }
  if (!good) {
    reader_->add(key_path(key), n, scalar_text(n), "must be an integer");
    return fallback;
  }
  if (v < lo || v > hi) {
    reader_->add(key_path(key), n, n.Scalar(), "must be in [" + number_text(lo) + ", " + number_text(hi) + "]");
    return fallback;
  }
  return v;
}

bool Section::boolean(const std::string& key, bool fallback) {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false")) return n.Scalar() == "true";
  reader_->add(key_path(key), n, scalar_text(n), "must be true or false");
  return fallback;
}

std::string Section::file_path(const std::string& key) {
  const std::string name = text(key);
  if (name.empty()) return name;
  const std::filesystem::path p(name);
  const std::string holder = reader_->source().file_of(key_path(key));
  if (p.is_absolute() || holder == "--set") return name;
  return (std::filesystem::path(holder).parent_path() / p).string();
}

std::string Section::text(const std::string& key) {
  const YAML::Node n = get(key);
  if (!n) {
    missing(key, "a string");
    return "";
  }
  if (!n.IsScalar()) {
    reader_->add(key_path(key), n, scalar_text(n), "must be a string");
    return "";
  }
  return n.Scalar();
}

std::string Section::choice(const std::string& key, const std::vector<std::string>& allowed) {
  if (!has(key)) {
    used_.insert(key);
    std::string all;
    for (const auto& a : allowed) all += (all.empty() ? "" : ", ") + a;
    missing(key, "one of: " + all);
    return allowed.front();
  }
  return choice(key, allowed, allowed.front());
}

std::string Section::choice(const std::string& key, const std::vector<std::string>& allowed,
                            const std::string& fallback) {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  if (n.IsScalar())
    for (const auto& a : allowed)
      if (n.Scalar() == a) return a;
  std::string all;
  for (const auto& a : allowed) all += (all.empty() ? "" : ", ") + a;
  reader_->add(key_path(key), n, scalar_text(n), "must be one of: " + all);
  return fallback;
}

std::vector<double> Section::numbers(const std::string& key, Limits lim, std::size_t min_count) {
  const YAML::Node n = get(key);
  if (!n) {
    missing(key, "a list of numbers");
    return std::vector<double>(min_count, lim.safe_value());
  }
  if (!n.IsSequence() || n.size() < min_count) {
    reader_->add(key_path(key), n, scalar_text(n),
                 "must be a list of at least " + std::to_string(min_count) + " numbers");
    return std::vector<double>(min_count, lim.safe_value());
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(scalar_number(n[i], key + "." + std::to_string(i), lim).value_or(lim.safe_value()));
  return out;
}

Eigen::Vector3d Section::vec3(const std::string& key) {
  if (!has(key)) {
    used_.insert(key);
    missing(key, "a list of 3 numbers");
    return Eigen::Vector3d::Zero();
  }
  return vec3(key, Eigen::Vector3d::Zero());
}

Eigen::Vector3d Section::vec3(const std::string& key, const Eigen::Vector3d& fallback) {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  if (!n.IsSequence() || n.size() != 3) {
    reader_->add(key_path(key), n, scalar_text(n), "must be a list of 3 numbers");
    return fallback;
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = scalar_number(n[i], key + "." + std::to_string(i), {}).value_or(fallback[i]);
  return v;
}

Section Section::sub(const std::string& key) {
  const YAML::Node n = get(key);
  if (!n) {
    missing(key, "a mapping");
    return Section(*reader_, YAML::Node(YAML::NodeType::Map), key_path(key));
  }
  if (!n.IsMap()) {
    reader_->add(key_path(key), n, scalar_text(n), "must be a mapping");
    return Section(*reader_, YAML::Node(YAML::NodeType::Map), key_path(key));
  }
  return Section(*reader_, n, key_path(key));
}

std::optional<Section> Section::optional_sub(const std::string& key) {
  if (!has(key)) return std::nullopt;
  return sub(key);
}

std::vector<Section> Section::list(const std::string& key) {
  const YAML::Node n = get(key);
  std::vector<Section> out;
  if (!n) {
    missing(key, "a list of mappings");
    return out;
  }
  if (!n.IsSequence() || n.size() == 0) {
    reader_->add(key_path(key), n, scalar_text(n), "must be a non-empty list of mappings");
    return out;
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = key_path(key) + "." + std::to_string(i);
    if (!n[i].IsMap()) {
      reader_->add(p, n[i], scalar_text(n[i]), "must be a mapping");
      continue;
    }
    out.emplace_back(*reader_, n[i], p);
  }
  return out;
}

namespace {

// Edit distance (insertions, deletions, substitutions, adjacent swaps) between two keys.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

}  // namespace

void Section::finish() {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (used_.count(key)) continue;
    // The nearest key this section reads, when it is near enough to be a misspelling of it.
    std::string nearest;
    std::size_t best = std::max<std::size_t>(1, key.size() / 3) + 1;
    for (const std::string& known : used_)
      if (const std::size_t dist = edit_distance(key, known); dist < best) {
        best = dist;
        nearest = known;
      }
    reader_->add(key_path(key), kv.first.Mark().is_null() ? kv.second : kv.first, scalar_text(kv.second),
                 "unknown key (not used by towsim; check its spelling" +
                     (nearest.empty() ? std::string(")") : ": did you mean '" + nearest + "'?)"));
  }
}

}  // namespace towsim::config
