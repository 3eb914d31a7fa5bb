// Readers of the configuration parts both vehicles share: actuators, lifting surfaces, PID loops, the
// hull of revolution and the added-mass matrix.
#pragma once
#include <string>

#include "towsim/config/reader.hpp"
#include "towsim/model/vehicle.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim::config {

Actuator read_actuator(Section s);
/// The aerodynamic properties of a surface (area, aspect ratio, slopes, stall, drag, actuator).
void read_foil(Section& s, LiftingSurface& ls);
/// A unit lift direction normal to the body x axis, at `key`.
void set_normal(Section& s, const std::string& key, LiftingSurface& ls);
Pid read_pid(Section s);
/// Hull geometry and coefficients; strips made. origin_at_centroid: the nose tip is placed so that the
/// body origin is the hull's centre of buoyancy (else the origin is mid-length).
void read_hull(Section s, Hull& h, bool origin_at_centroid);
/// Diagonal terms surge_kg .. yaw_kg_m2, and the optional couplings sway_yaw_kg_m (M_A(v, r)),
/// heave_pitch_kg_m (M_A(w, q)) and sway_roll_kg_m (M_A(v, p)). Finishes the section.
Mat6 read_added_mass(Section& s);

}  // namespace towsim::config
