#include "towsim/config/source.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "towsim/config/error.hpp"
#include "towsim/io/bounded_file.hpp"

namespace towsim::config {
namespace fs = std::filesystem;

namespace {

// Every mapping's keys must be unique scalars (yaml-cpp keeps duplicates and answers with the first):
// each duplicate is a problem naming both lines. Aliases make a document a graph that can expand
// exponentially; more than kMaxNodes visited nodes is refused. An alias inside its own anchor
// (`a: &a [*a]`) makes it a cycle, which every later walk would follow until the stack ran out: nesting
// deeper than kMaxDepth levels is refused (a configuration nests a few).
constexpr std::size_t kMaxNodes = 1000000;
constexpr int kMaxDepth = 64;

void check_keys(const YAML::Node& node, const std::string& path, const std::string& name, std::size_t& visited,
                std::vector<Problem>& problems, int depth = 0) {
  if (++visited > kMaxNodes) {
    if (visited == kMaxNodes + 1)
      problems.push_back({name, 0, "(document)", "", "more than 1000000 values (aliases expanding?)"});
    return;
  }
  if (depth > kMaxDepth) {
    visited = kMaxNodes + 2;  // stop the whole walk: one problem is enough
    const std::string where = path.size() > 40 ? path.substr(0, 40) + "..." : path;
    problems.push_back({name, node.Mark().is_null() ? 0 : node.Mark().line + 1, where, "",
                        "nests deeper than 64 levels (an alias inside its own anchor, such as a: &a [*a]?)"});
    return;
  }
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size() && visited <= kMaxNodes; ++i)
      check_keys(node[i], path.empty() ? std::to_string(i) : path + "." + std::to_string(i), name, visited, problems,
                 depth + 1);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) {
      problems.push_back({name, kv.first.Mark().line + 1, path.empty() ? "(document)" : path, "",
                          "a key must be plain text, not a list or mapping"});
      continue;
    }
    const std::string key = kv.first.Scalar();
    const std::string sub = path.empty() ? key : path + "." + key;
    const int line = kv.first.Mark().line + 1;
    if (auto [it, fresh] = seen.emplace(key, line); !fresh)
      problems.push_back({name, line, sub, "", "duplicate key (first given at line " + std::to_string(it->second) +
                                                  "); give each key once"});
    check_keys(kv.second, sub, name, visited, problems, depth + 1);
    if (visited > kMaxNodes) return;
  }
}

// Where each document of a YAML stream starts, and nothing else (no nodes are built).
struct DocumentStarts : YAML::EventHandler {
  YAML::Mark start;
  void OnDocumentStart(const YAML::Mark& mark) override { start = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// A file must hold one document: YAML::Load would read the first and ignore the rest without a word. This
// does not use YAML::LoadAll, which never returns on a document that consumes no token (a lone ',':
// yaml-cpp issue 1040, fixed upstream after the 0.7 that Debian ships): a document that starts where the
// previous one did is such a token, and an error.
void check_one_document(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  if (!parser.HandleNextDocument(starts)) return;
  YAML::Mark previous = starts.start;
  if (!parser.HandleNextDocument(starts)) return;
  const YAML::Mark second = starts.start;
  // A stuck token makes every later document start at the same place (the second, or the third after a
  // first document that ended just before the token).
  const bool stuck = second.pos == previous.pos || (parser.HandleNextDocument(starts) && starts.start.pos == second.pos);
  if (stuck)
    throw ConfigError({{name, starts.start.line + 1, "(document)", "",
                        "YAML syntax error: a ',' or other token that belongs inside [ ] or { }"}});
  throw ConfigError({{name, second.line + 1, "(document)", "",
                      "a second YAML document ('---'): a file holds one configuration"}});
}

YAML::Node parse(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    check_one_document(text, name);
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError({{name, e.mark.line + 1, "(document)", "", "YAML syntax error: " + e.msg}});
  } catch (const YAML::Exception& e) {
    throw ConfigError({{name, e.mark.is_null() ? 0 : e.mark.line + 1, "(document)", "", "cannot read YAML: " + e.msg}});
  }
  std::vector<Problem> problems;
  std::size_t visited = 0;
  check_keys(root, "", name, visited, problems);
  if (!problems.empty()) throw ConfigError(problems);
  return root;
}

}  // namespace

std::string read_config_file(const std::string& path, const std::string& referrer, const std::string& key, int line) {
  io::BoundedFile f = io::read_bounded_file(path, kMaxConfigBytes, "configuration file");
  if (!f.problem.empty()) throw ConfigError({{referrer, line, key, path, f.problem}});
  // A binary file is not a configuration: say what it is rather than report YAML syntax in it.
  if (f.text.rfind("\x89HDF\r\n\x1a\n", 0) == 0)
    throw ConfigError({{path, 0, "(document)", "", "an HDF5 file (a towsim output?), not a YAML configuration"}});
  if (f.text.find('\0') != std::string::npos)
    throw ConfigError({{path, 0, "(document)", "", "a binary file (it holds NUL bytes), not a YAML configuration"}});
  return std::move(f.text);
}

namespace {

std::string join_path(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

// Deep merge: mappings merge key by key, a null removes the key (as --set key=null), anything else
// replaces.
void merge_into(YAML::Node base, const YAML::Node& over) {
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    if (kv.second.IsNull())
      base.remove(key);
    else if (base[key] && base[key].IsMap() && kv.second.IsMap())
      merge_into(base[key], kv.second);
    else
      base[key] = kv.second;
  }
}

// Where each key path came from: the file that set it and the line of its key there (none: the key has no
// mark, as a key made by a merge).
struct Origins {
  std::map<std::string, std::string>& file;
  std::map<std::string, int>& line;
  std::set<std::string>& calibrations;  ///< the calibration files applied
  void set(const std::string& path, const std::string& f, const YAML::Node& key) {
    file[path] = f;
    if (key.Mark().is_null()) line.erase(path);
    else line[path] = key.Mark().line + 1;
  }
  // Forgets the origins of every path below `path` (its value is being replaced).
  void forget_below(const std::string& path) {
    const std::string prefix = path + ".";
    erase_below(file, prefix);
    erase_below(line, prefix);
  }

 private:
  template <class Map>
  static void erase_below(Map& m, const std::string& prefix) {
    for (auto it = m.lower_bound(prefix); it != m.end() && it->first.rfind(prefix, 0) == 0;) it = m.erase(it);
  }
};

// merge_into, recording `file` as the origin of what `over` sets: each value it replaces or adds, not the
// mappings it merges into (they keep the origin of the file that opened them).
void merge_recorded(YAML::Node base, const YAML::Node& over, const std::string& path, const std::string& file,
                    Origins& o) {
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>(), sub = join_path(path, key);
    if (base[key] && base[key].IsMap() && kv.second.IsMap()) {
      merge_recorded(base[key], kv.second, sub, file, o);
      continue;
    }
    o.forget_below(sub);
    o.set(sub, file, kv.first);
    if (kv.second.IsNull()) base.remove(key);
    else base[key] = kv.second;
  }
}

// The name of an included file: lexically normalised (configs/vehicles/../cables/x.yaml reads as
// configs/cables/x.yaml) where that is the file the system opens, else as written (a symbolic link to a
// folder followed by '..' leads elsewhere than the normalised name).
std::string include_name(const fs::path& written) {
  const fs::path normal = written.lexically_normal();
  std::error_code ec;
  if (normal == written || !fs::exists(written, ec) || (fs::exists(normal, ec) && fs::equivalent(written, normal, ec)))
    return normal.string();
  return written.string();
}

// A file's root may name a calibration (`calibration: path.yaml`, relative to the file): a mapping of fitted
// values (towsim calibrate writes it) merged over the file's own resolved keys, so that the calibrated values
// win over the estimates the file includes, while a file that includes this one can still override them.
// Only sections the file's configuration has are calibrated.
void apply_calibration(YAML::Node root, const fs::path& dir, const std::string& file, Origins& origins) {
  const YAML::Node c = root["calibration"];
  if (!c) return;
  if (!c.IsScalar())
    throw ConfigError({{file, c.Mark().line + 1, "calibration", "", "must be a file path (a calibration written by towsim calibrate)"}});
  const std::string cal_file = include_name(dir / c.as<std::string>());
  const YAML::Node values = parse(read_config_file(cal_file, file, "calibration", c.Mark().is_null() ? 0 : c.Mark().line + 1), cal_file);
  if (!values.IsMap()) throw ConfigError({{cal_file, 1, "calibration", "", "a calibration file must hold a mapping"}});
  if (values["include"] || values["calibration"])
    throw ConfigError({{cal_file, 1, values["include"] ? "include" : "calibration", "",
                        "a calibration file holds values only (no include or calibration keys)"}});
  root.remove("calibration");
  origins.calibrations.insert(cal_file);
  // A section the configuration does not have is not created: one calibration of the whole system also
  // serves a configuration without some of its parts (the prescribed tow point has no tow vehicle).
  for (const auto& kv : values) {
    const std::string key = kv.first.as<std::string>();
    if (!root[key]) continue;
    YAML::Node one(YAML::NodeType::Map);
    one[kv.first] = kv.second;
    merge_recorded(root, one, "", cal_file, origins);
  }
}

// The files of the include chain being resolved, the outermost first, each as its canonical path (for
// the cycle check) and as named (for the message).
struct IncludeChain {
  std::vector<std::string> canonical, named;
};

std::string canonical_name(const std::string& file) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::path(file), ec);
  return ec ? fs::path(file).lexically_normal().string() : c.string();
}

// Resolves `include:` keys below `node` (a file's own tree), recording the file of every path. Nodes
// without includes are kept as they are, so that their line marks survive for error messages.
YAML::Node resolve(YAML::Node node, const std::string& path, const fs::path& dir, const std::string& file,
                   Origins& origins, IncludeChain& chain) {
  if (!node.IsMap()) return node;
  YAML::Node base;
  bool has_base = false;  // (a default YAML::Node is a valid null node, so it cannot say this itself)
  if (const auto inc = node["include"]) {
    has_base = true;
    if (!inc.IsScalar() || inc.Scalar().empty())
      throw ConfigError({{file, inc.Mark().line + 1, join_path(path, "include"), "", "must be a file path"}});
    const std::string inc_file = include_name(dir / inc.as<std::string>());
    const fs::path inc_path = inc_file;
    const std::string inc_canonical = canonical_name(inc_file);
    const auto seen = std::find(chain.canonical.begin(), chain.canonical.end(), inc_canonical);
    if (seen != chain.canonical.end()) {
      std::string cycle;
      for (auto i = static_cast<std::size_t>(seen - chain.canonical.begin()); i < chain.named.size(); ++i)
        cycle += chain.named[i] + " -> ";
      const bool self = seen + 1 == chain.canonical.end();
      throw ConfigError({{file, inc.Mark().line + 1, join_path(path, "include"), inc.as<std::string>(),
                          (self ? "includes itself (" : "closes a cycle of includes (") + cycle + inc_file + ")"}});
    }
    if (chain.named.size() > 16)
      throw ConfigError({{file, inc.Mark().line + 1, join_path(path, "include"), inc.as<std::string>(),
                          "includes nest deeper than 16 files"}});
    const YAML::Node inc_root = parse(read_config_file(inc_file, file, join_path(path, "include"), inc.Mark().line + 1), inc_file);
    chain.canonical.push_back(inc_canonical);
    chain.named.push_back(inc_file);
    base = resolve(inc_root, path, inc_path.parent_path(), inc_file, origins, chain);
    chain.canonical.pop_back();
    chain.named.pop_back();
    if (!base.IsMap())
      throw ConfigError({{file, inc.Mark().line + 1, join_path(path, "include"), inc.as<std::string>(),
                          "an included file must hold a mapping (" + inc_file + " does not)"}});
    node.remove("include");
  }
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string sub = join_path(path, key);
    if (!(has_base && base[key] && base[key].IsMap() && kv.second.IsMap())) origins.forget_below(sub);
    origins.set(sub, file, kv.first);
    YAML::Node child = resolve(kv.second, sub, dir, file, origins, chain);
    if (!child.is(kv.second)) node[key] = child;  // reassigning an unchanged node would drop its marks
  }
  if (has_base) merge_into(base, node);
  YAML::Node out = has_base ? base : node;
  if (path.empty()) apply_calibration(out, dir, file, origins);
  return out;
}

}  // namespace

Source Source::from_string(const std::string& text, const std::string& name,
                           const std::vector<std::string>& overrides) {
  Source s;
  s.name_ = name;
  s.file_of_path_[""] = name;
  const fs::path dir = fs::path(name).parent_path();
  Origins origins{s.file_of_path_, s.line_of_path_, s.calibration_files_};
  IncludeChain chain{{canonical_name(name)}, {name}};
  s.root_ = resolve(parse(text, name), "", dir, name, origins, chain);
  if (!s.root_.IsMap()) throw ConfigError({{name, 1, "(document)", "", "a configuration must be a mapping"}});
  s.record_lines(s.root_, "");
  for (const auto& o : overrides) s.apply_override(o);
  return s;
}

void Source::record_lines(const YAML::Node& node, const std::string& path) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string sub = join_path(path, kv.first.as<std::string>());
      // (a key path whose file is recorded has the line of its key in that file, or none)
      if (!kv.first.Mark().is_null() && !file_of_path_.count(sub)) line_of_path_.emplace(sub, kv.first.Mark().line + 1);
      record_lines(kv.second, sub);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string sub = join_path(path, std::to_string(i));
      if (!node[i].Mark().is_null()) line_of_path_.emplace(sub, node[i].Mark().line + 1);
      record_lines(node[i], sub);
    }
  }
}

int Source::line_of(const std::string& key_path) const {
  std::string p = key_path;
  while (!p.empty()) {
    if (auto it = line_of_path_.find(p); it != line_of_path_.end()) return it->second;
    const auto dot = p.rfind('.');
    p = dot == std::string::npos ? "" : p.substr(0, dot);
  }
  return 0;
}

Source Source::from_file(const std::string& path, const std::vector<std::string>& overrides) {
  return from_string(read_config_file(path, "(command line)", "(file)"), path, overrides);
}

void Source::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError({{"--set", 0, assignment, "", "expected key.path=value"}});
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  // The path: dot-separated names of letters, digits, '_' and '-'; numbers index lists.
  std::vector<std::string> parts;
  for (std::size_t from = 0;;) {
    const auto dot = key.find('.', from);
    parts.push_back(key.substr(from, dot == std::string::npos ? std::string::npos : dot - from));
    if (dot == std::string::npos) break;
    from = dot + 1;
  }
  for (const auto& p : parts) {
    if (p.empty())
      throw ConfigError({{"--set", 0, key, text, "empty part in the key path (two dots, or a dot at an end)"}});
    if (p.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
      throw ConfigError({{"--set", 0, key, text, "key path part '" + p + "' may hold only letters, digits, '_' and '-'"}});
  }
  YAML::Node value = parse(text, "--set " + key);
  const auto prefix = [&](std::size_t i) {
    std::string s;
    for (std::size_t k = 0; k <= i; ++k) s += (k ? "." : "") + parts[k];
    return s;
  };
  // Walks to the child `part` of `cur` (the i-th part): a list takes an index 0..n-1, a mapping a key
  // (created when `create`), a plain value nothing.
  const auto child = [&](YAML::Node cur, std::size_t i, bool create) -> YAML::Node {
    const std::string& part = parts[i];
    const std::string where = i == 0 ? "the configuration" : "'" + prefix(i - 1) + "'";
    if (cur.IsSequence()) {
      const bool number = part.size() <= 9 && part.find_first_not_of("0123456789") == std::string::npos;
      const std::size_t k = number ? static_cast<std::size_t>(std::atol(part.c_str())) : 0;
      if (cur.size() == 0) throw ConfigError({{"--set", 0, key, text, where + " is an empty list"}});
      if (!number || k >= cur.size())
        throw ConfigError({{"--set", 0, key, text,
                            where + " is a list of " + std::to_string(cur.size()) + "; index it with 0 to " +
                                std::to_string(cur.size() - 1) + ", not '" + part + "'"}});
      return cur[k];
    }
    if (cur.IsScalar())
      throw ConfigError({{"--set", 0, key, text, where + " is a value ('" + cur.Scalar() + "'), not a mapping"}});
    if (!cur.IsMap() && !cur.IsNull())
      throw ConfigError({{"--set", 0, key, text, where + " is not a mapping"}});
    if (create && !cur[part]) {
      cur[part] = YAML::Node(YAML::NodeType::Map);
      file_of_path_[prefix(i)] = "--set";  // a mapping --set made: its errors are --set's, not the parent file's
      made_by_.emplace(prefix(i), assignment);
    }
    return cur[part];
  };
  YAML::Node cur;
  cur.reset(root_);  // (yaml-cpp: operator= on a node writes into it; reset() rebinds)
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) cur.reset(child(cur, i, true));
  const std::size_t last = parts.size() - 1;
  if (cur.IsSequence()) {
    (void)child(cur, last, false);  // checks the index
    cur[static_cast<std::size_t>(std::atol(parts[last].c_str()))] = value;
  } else if (value.IsNull() && cur.IsMap()) {
    cur.remove(parts[last]);  // key=null removes the key (a section, say the tow vehicle's turn)
  } else {
    (void)child(YAML::Node(cur), last, false);  // a plain value or a non-mapping is refused
    cur[parts[last]] = value;
  }
  file_of_path_[key] = "--set";
}

Source Source::with_overrides(const std::vector<std::string>& overrides) const {
  Source s;
  s.name_ = name_;
  s.file_of_path_ = file_of_path_;
  s.line_of_path_ = line_of_path_;
  s.marks_lost_ = true;
  s.made_by_ = made_by_;
  s.root_ = YAML::Clone(root_);
  for (const auto& o : overrides) s.apply_override(o);
  return s;
}

std::pair<std::string, std::string> Source::made_by_override(const std::string& key_path) const {
  for (std::size_t dot = 0;; ++dot) {
    dot = key_path.find('.', dot);
    const std::string prefix = key_path.substr(0, dot);
    if (const auto it = made_by_.find(prefix); it != made_by_.end()) return *it;
    if (dot == std::string::npos) return {};
  }
}

std::string Source::file_of(const std::string& key_path) const {
  std::string p = key_path;
  while (true) {
    if (auto it = file_of_path_.find(p); it != file_of_path_.end()) return it->second;
    if (p.empty()) return name_;
    const auto dot = p.rfind('.');
    p = dot == std::string::npos ? "" : p.substr(0, dot);
  }
}

std::string Source::calibrated_by(const std::string& key_path) const {
  const std::string f = file_of(key_path);
  return calibration_files_.count(f) ? f : "";
}

std::pair<std::string, int> Source::origin(const std::string& key_path) const {
  std::string p = key_path;
  while (true) {
    if (auto it = line_of_path_.find(p); it != line_of_path_.end()) return {file_of(key_path), it->second};
    if (file_of_path_.count(p) || p.empty()) return {file_of(key_path), 0};
    const auto dot = p.rfind('.');
    p = dot == std::string::npos ? "" : p.substr(0, dot);
  }
}

std::string Source::resolved_text() const {
  YAML::Emitter e;
  e << root_;
  return e.c_str();
}

}  // namespace towsim::config
