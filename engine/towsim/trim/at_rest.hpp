// The tow vehicle at rest (no way on): where it floats on its surface-piercing mast. Under way its planes,
// its speed and the tow load set its depth; if the engine stops, only buoyancy holds it up, so a ballast
// and fuel state that the hull and the whole mast cannot carry sinks the vehicle. The hull is always
// immersed in the model (the broach ends a run), so at zero heel and trim the mast's immersion is
//   l = (m + m_load - rho V_hull) / (rho A_mast),
// with m the vehicle's mass (fixed mass, ballast water, fuel bags' contents) and m_load a weight in water
// hanging from it, as a mass. The immersed volume A_mast l follows from the weight alone, so l holds at any
// heel or trim while the hull is under; the depth of the hull for it depends on the trim, which a CG off
// the mast's axis gives and this leaves out.
#pragma once
#include <string>
#include <vector>

#include "towsim/model/model.hpp"

namespace towsim {

struct AtRest {
  double mass = 0.0;            ///< the vehicle's, with any hanging load [kg]
  double hull_buoyancy = 0.0;   ///< rho V_hull, as a mass [kg]
  double max_buoyancy = 0.0;    ///< with the mast immersed to its top, as a mass [kg]
  double mast_immersion = 0.0;  ///< l above; < 0: the hull would rise through the surface [m]
  double mast_height = 0.0;     ///< [m]
  bool sinks() const { return mass > max_buoyancy; }
  double reserve() const { return max_buoyancy - mass; }  ///< buoyancy left with the mast under [kg]
};

/// tanks: water per tank [m^3]; fuel_fill in [0, 1]; load: weight in water hanging from the vehicle [kg].
AtRest at_rest(const Vehicle& v, double rho, const std::vector<double>& tanks, double fuel_fill, double load = 0.0);

/// The water each tank holds at its fullest over its schedule (from its initial water) [m^3].
std::vector<double> fullest_tanks(const Vehicle& v);

/// The weight in water, as a mass, of a model's tow hanging straight down from its tow vehicle: the cable's
/// wet weight over its whole length and the end body's net weight (a towfish lighter than water takes off
/// at most the cable's weight) [kg]. Docked: the towfish's net weight, light or not. 0 without a tow
/// vehicle or with the cable's end anchored.
double hanging_tow(const Model& m);

/// A model's tow vehicle at rest (the model must have one: top.type == vehicle): in its initial state, the
/// heaviest it can become (all its fuel burnt, which adds rho / rho_fuel - 1 of the fuel's mass, and its
/// tanks at the fullest their schedules take them to), and in its initial state with the tow hanging below.
/// A docked towfish is carried in all three (its weight in water is part of the vehicle's), and tow is 0.
struct AtRestReport {
  AtRest start, heaviest, with_tow;
  double tow = 0.0;             ///< hanging_tow [kg]
  bool tanks_fill = false;      ///< a schedule takes some tank above its initial water
  std::string text() const;     ///< one line: immersion or shortfall of each state
  /// Empty unless the vehicle alone sinks in one of its states: "N kg short", and when.
  std::string shortfall() const;
  std::string warning() const;  ///< the shortfall as a sentence (empty if none)
};
AtRestReport at_rest_report(const Model& m);

}  // namespace towsim
