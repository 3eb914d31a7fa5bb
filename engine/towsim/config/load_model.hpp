// Configuration -> Model: reads a run configuration (YAML) strictly, converts units named in keys
// (`_deg`, `_kn`) to SI, derives what the physics needs (link lengths, mass matrices, fin mixing, strips),
// checks cross-key consistency, and throws ConfigError listing every problem found.
// The keys, their units and defaults are documented in docs/config.md.
#pragma once
#include <string>
#include <vector>

#include "towsim/config/reader.hpp"
#include "towsim/config/source.hpp"
#include "towsim/model/model.hpp"

namespace towsim::config {

/// keep_text: store the resolved configuration in Model::config_text (for run output files; a study's
/// cases skip it, since emitting YAML costs more than the rest of loading).
Model load_model(const Source& source, bool keep_text = true);
Model load_model_file(const std::string& path, const std::vector<std::string>& overrides = {});
Model load_model_string(const std::string& yaml, const std::string& name = "(inline)",
                        const std::vector<std::string>& overrides = {});

/// Reads the `towfish:` section (load_towfish.cpp).
void read_towfish(Section s, Towfish& f, const Environment& env);
/// Reads the `vehicle:` section, the tow vehicle (load_vehicle.cpp).
void read_vehicle(Section s, Vehicle& v, const Environment& env);

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kKnot = 1852.0 / 3600.0;

}  // namespace towsim::config
