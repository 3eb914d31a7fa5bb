// Prescribed tow-point kinematics (the limit of an infinitely large tow vehicle): straight tow, a steady
// turn of given radius entered from a straight leg (and optionally left after a given turn angle), or a
// time table of positions interpolated by cubic Hermite segments (slopes given, or a natural cubic spline).
#pragma once
#include <Eigen/Core>

#include "towsim/model/model.hpp"

namespace towsim {

struct TowPointState {
  Eigen::Vector3d p, v, a;  ///< NED position [m], velocity [m/s], acceleration [m/s^2]
};

TowPointState tow_point(const TowPointMotion& m, double t);

/// Slopes of the natural cubic spline through (t_i, p_i), for tables without velocities.
std::vector<Eigen::Vector3d> natural_spline_slopes(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p);

}  // namespace towsim
