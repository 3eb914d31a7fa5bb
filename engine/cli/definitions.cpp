// What kind of definition a YAML file holds (run configuration, study, calibration), from its top-level
// keys, so that a file given to another kind's command gets one line naming the command that takes it.
#include "commands.hpp"
#include "common.hpp"
#include "towsim/config/error.hpp"
#include "towsim/config/load_model.hpp"

namespace towsim::cli {

DefinitionKind definition_kind(const YAML::Node& root) {
  if (!root.IsMap()) return DefinitionKind::unknown;
  if (root["parameters"] || root["targets"]) return DefinitionKind::calibration;
  if (root["factors"] || root["design"]) return DefinitionKind::study;
  for (const char* key : {"simulation", "cable", "vehicle", "end_body", "top_end", "tow_point", "include"})
    if (root[key]) return DefinitionKind::configuration;
  return root["base"] ? DefinitionKind::study : DefinitionKind::unknown;
}

void require_kind(const std::string& path, const YAML::Node& root, DefinitionKind want) {
  const DefinitionKind kind = definition_kind(root);
  if (kind == want || kind == DefinitionKind::unknown) return;  // the loader lists what is missing
  const char* what[] = {"a run configuration (it has 'simulation', 'cable' or 'vehicle', and no 'base', 'factors' or 'design')",
                        "a study definition (it has 'base', 'factors' or 'design')",
                        "a calibration definition (it has 'parameters' or 'targets')"};
  const char* command[] = {"run", "study", "calibrate"};
  const char* wanted[] = {"a run configuration", "a study definition", "a calibration definition"};
  const int k = static_cast<int>(kind);
  throw UsageError(path + " is " + what[k] + ", not " + wanted[static_cast<int>(want)] + ": run it with 'towsim " +
                   command[k] + " " + path + "', check it with 'towsim check " + path + "'");
}

void require_kind(const std::string& path, DefinitionKind want) {
  require_kind(path, config::Source::from_file(path).root(), want);
}

Model load_configuration(const std::string& path, const config::Source& source) {
  try {
    return config::load_model(source);
  } catch (const config::CrossCheckError&) {
    throw;
  } catch (const config::ConfigError& e) {
    // Without `simulation` (here or in a file included) the file is a part of a configuration: its problems
    // as a whole one (tens of missing keys, its own keys unknown at the top level) are one, named once.
    // Unless a key of its own is a misspelt `simulation`: then it is a whole one with a typo, listed as such.
    if (!source.root().IsMap() || source.root()["simulation"]) throw;
    for (const config::Problem& p : e.problems())
      if (p.message.find("did you mean 'simulation'") != std::string::npos) throw;
    throw config::ConfigError(
        {{path, 0, "simulation", "",
          "required key is missing (a mapping, here or in a file included): the file reads as a part of a "
          "configuration (a file to include, or a calibration to name with `calibration:`), not a whole one, so the "
          "other keys it lacks are not listed; run or check a configuration that includes it (configs/default.yaml)"}});
  }
}

config::Source configuration_source(const std::string& path, const std::vector<std::string>& sets) {
  config::Source source = config::Source::from_file(path);
  require_kind(path, source.root(), DefinitionKind::configuration);
  return sets.empty() ? source : source.with_overrides(sets);
}

}  // namespace towsim::cli
