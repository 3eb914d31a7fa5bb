// One 6-DOF body end's evaluation before the tension solve: controller, actuators and (for the vehicle)
// propulsion, tanks, fuel and guidance write their derivatives into xdot; the body's mass matrix and
// every non-cable load go into the EndState for end_mobility().
#pragma once
#include <Eigen/Core>
#include <vector>

#include "towsim/coupling/end.hpp"
#include "towsim/physics/mass_properties.hpp"
#include "towsim/physics/mast.hpp"
#include "towsim/physics/propulsion.hpp"
#include "towsim/physics/vehicle_control.hpp"

namespace towsim {

/// What the recorder reads of a body's last evaluation.
struct BodyOutputs {
  std::vector<double> command, deflection;  ///< per surface [rad]
  PropulsionOutput propulsion;              ///< vehicle only
  MassProperties mass;                      ///< vehicle only
  MastLoads mast;                           ///< vehicle only
  VehicleCommand control{};                 ///< vehicle only
};

void towfish_eval(const Model& m, const Towfish& f, const BodySlots& slots,
                  const Eigen::Ref<const Eigen::VectorXd>& x, EndState& es, BodyOutputs& out,
                  Eigen::Ref<Eigen::VectorXd> xdot);

void vehicle_eval(const Model& m, const Vehicle& v, const BodySlots& slots, double t,
                  const Eigen::Ref<const Eigen::VectorXd>& x, EndState& es, BodyOutputs& out,
                  Eigen::Ref<Eigen::VectorXd> xdot);

/// Zero scope: the towfish carried rigidly on the vehicle, its tow point on the vehicle's, surfaces at zero.
void add_docked_towfish(const Model& m, EndState& vehicle, BodyOutputs& fish);

/// d(volume)/dt of tank i at time t: its scheduled rate, stopped at empty and full.
double tank_rate(const BallastTank& tank, double t, double volume);

}  // namespace towsim
