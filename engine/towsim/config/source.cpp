#include "towsim/config/source.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "towsim/config/error.hpp"

namespace towsim::config {
namespace fs = std::filesystem;

namespace {

YAML::Node parse(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError({{name, e.mark.line + 1, "(document)", "", "YAML syntax error: " + e.msg}});
  }
}

std::string read_text(const std::string& path, const std::string& referrer) {
  std::ifstream in(path);
  if (!in) throw ConfigError({{referrer, 0, "include", path, "cannot open file"}});
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string join_path(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

// Deep merge: mappings merge key by key, anything else replaces.
void merge_into(YAML::Node base, const YAML::Node& over) {
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    if (base[key] && base[key].IsMap() && kv.second.IsMap())
      merge_into(base[key], kv.second);
    else
      base[key] = kv.second;
  }
}

// Forgets the recorded files of every path below `path` (its value is being replaced).
void forget_below(std::map<std::string, std::string>& file_of, const std::string& path) {
  const std::string prefix = path + ".";
  for (auto it = file_of.lower_bound(prefix); it != file_of.end() && it->first.rfind(prefix, 0) == 0;)
    it = file_of.erase(it);
}

// Resolves `include:` keys below `node` (a file's own tree), recording the file of every path. Nodes
// without includes are kept as they are, so that their line marks survive for error messages.
YAML::Node resolve(YAML::Node node, const std::string& path, const fs::path& dir, const std::string& file,
                   std::map<std::string, std::string>& file_of, int depth) {
  if (depth > 16) throw ConfigError({{file, node.Mark().line + 1, path, "", "includes nest deeper than 16"}});
  if (!node.IsMap()) return node;
  YAML::Node base;
  bool has_base = false;  // (a default YAML::Node is a valid null node, so it cannot say this itself)
  if (const auto inc = node["include"]) {
    has_base = true;
    if (!inc.IsScalar())
      throw ConfigError({{file, inc.Mark().line + 1, join_path(path, "include"), "", "must be a file path"}});
    const fs::path inc_path = dir / inc.as<std::string>();
    const std::string inc_file = inc_path.lexically_normal().string();
    base = resolve(parse(read_text(inc_file, file), inc_file), path, inc_path.parent_path(), inc_file, file_of,
                   depth + 1);
    if (!base.IsMap()) throw ConfigError({{inc_file, 1, path, "", "an included file must hold a mapping"}});
    node.remove("include");
  }
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string sub = join_path(path, key);
    if (!(has_base && base[key] && base[key].IsMap() && kv.second.IsMap())) forget_below(file_of, sub);
    file_of[sub] = file;
    YAML::Node child = resolve(kv.second, sub, dir, file, file_of, depth);
    if (!child.is(kv.second)) node[key] = child;  // reassigning an unchanged node would drop its marks
  }
  if (!has_base) return node;
  merge_into(base, node);
  return base;
}

}  // namespace

Source Source::from_string(const std::string& text, const std::string& name,
                           const std::vector<std::string>& overrides) {
  Source s;
  s.name_ = name;
  s.file_of_path_[""] = name;
  const fs::path dir = fs::path(name).parent_path();
  s.root_ = resolve(parse(text, name), "", dir, name, s.file_of_path_, 0);
  if (!s.root_.IsMap()) throw ConfigError({{name, 1, "(document)", "", "a configuration must be a mapping"}});
  for (const auto& o : overrides) s.apply_override(o);
  return s;
}

Source Source::from_file(const std::string& path, const std::vector<std::string>& overrides) {
  return from_string(read_text(path, "(command line)"), path, overrides);
}

void Source::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError({{"--set", 0, assignment, "", "expected key.path=value"}});
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value = parse(text, "--set " + key);
  // Walk (and create) the mappings along the path; numeric parts index sequences.
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  std::vector<YAML::Node> chain{root_};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    const bool index = !parts[i].empty() && parts[i].find_first_not_of("0123456789") == std::string::npos;
    if (cur.IsSequence() && index) {
      const std::size_t k = std::stoul(parts[i]);
      if (k >= cur.size()) throw ConfigError({{"--set", 0, key, text, "index " + parts[i] + " out of range"}});
      chain.push_back(cur[k]);
    } else {
      if (cur.IsScalar()) throw ConfigError({{"--set", 0, key, text, "'" + parts[i] + "' is not a mapping"}});
      if (!cur[parts[i]]) cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      chain.push_back(cur[parts[i]]);
    }
  }
  YAML::Node parent = chain.back();
  const std::string& last = parts.back();
  const bool index = last.find_first_not_of("0123456789") == std::string::npos;
  if (parent.IsSequence() && index) {
    const std::size_t k = std::stoul(last);
    if (k >= parent.size()) throw ConfigError({{"--set", 0, key, text, "index " + last + " out of range"}});
    parent[k] = value;
  } else if (value.IsNull() && parent.IsMap()) {
    parent.remove(last);  // key=null removes the key (a section, say the tow vehicle's turn)
  } else {
    parent[last] = value;
  }
  file_of_path_[key] = "--set";
}

Source Source::with_overrides(const std::vector<std::string>& overrides) const {
  Source s;
  s.name_ = name_;
  s.file_of_path_ = file_of_path_;
  s.root_ = YAML::Clone(root_);
  for (const auto& o : overrides) s.apply_override(o);
  return s;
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

std::string Source::resolved_text() const {
  YAML::Emitter e;
  e << root_;
  return e.c_str();
}

}  // namespace towsim::config
