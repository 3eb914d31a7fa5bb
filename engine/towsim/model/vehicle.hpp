// The tow vehicle (RMV, DOLPHIN Mk 2 class) and the parts it shares with the towfish: the hull of
// revolution, the surface-piercing mast, near-surface terms, propulsion (engine, governor, shaft,
// propellers), variable ballast tanks, fuel bags, the autopilot with its control allocation, and guidance.
// Everything in SI units and radians; body origin at the hull's centre of buoyancy, x forward, z down.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "towsim/model/guidance.hpp"
#include "towsim/model/surface.hpp"

namespace towsim {

/// Axisymmetric hull: axial drag, Allen & Perkins cross-flow drag by strips, viscous body lift, roll damping.
/// Strips are midpoint strips of the radius profile (elliptic nose, parallel middle body, conical tail).
struct Hull {
  double length = 0.0, diameter = 0.0;  ///< [m]
  double nose_x = 0.0;                  ///< x of the nose tip [m] (towfish: length / 2)
  double axial_drag_coeff = 0.0;        ///< on the frontal area [-]
  double crossflow_drag_coeff = 1.1;    ///< C_dc [-]
  double body_lift_coeff = 0.0;         ///< per rad on the frontal area [-], acting at body_lift_x
  double body_lift_x = 0.0;             ///< [m]
  double roll_damping = 0.0;            ///< K_pp [N m s^2]
  std::vector<double> strip_x, strip_dx, strip_radius;  ///< strip centres, widths and radii [m]
  double frontal_area() const { return 0.25 * 3.14159265358979323846 * diameter * diameter; }
};

/// Surface-piercing mast: a vertical strut of constant section rising from the hull top at x = x_b. Its
/// immersed length follows the vehicle's depth, heel and trim exactly (the line from its foot to the
/// surface), so buoyancy, waterplane stiffness, side force and drag all depend on immersion.
struct Mast {
  bool present = false;
  double x = 0.0;                 ///< body x of the mast axis [m]
  double foot_z = 0.0;            ///< body z of the mast foot (hull top, negative) [m]
  double height = 0.0;            ///< length above the foot [m]
  double chord = 0.0, thickness = 0.0;  ///< section [m]
  double section_area = 0.0;      ///< waterplane area of the section [m^2]
  double lift_slope = 0.0;        ///< side-force slope per rad of local sideslip, on chord x immersion [1/rad]
  double crossflow_drag_coeff = 1.1;  ///< lateral, on chord [-]
  double drag_coeff = 0.1;        ///< axial, on thickness [-]
  /// Side force of the streamlines' curvature in a turn (thin-aerofoil theory: a straight section of chord
  /// c in flow curving with radius R = u / r acts as one of camber c / (8 R): dC_L = pi c r / (2 u) toward
  /// the turn's centre). A multiplier: 1 is the theory, 0 leaves it out (as SIMRMS did) [-].
  double curvature_factor = 1.0;
};

/// Depth-dependent near-surface terms of the hull (wave making, suction), each decaying as
/// exp(-(d - R) / decay_length) with the hull-axis depth d and hull radius R; q = 1/2 rho u^2.
///   X_wave = -C_w q A_f f(d),  Z_suction = -C_z q L D f(d) (toward the surface),  M = C_m q L^2 D f(d)
struct NearSurface {
  double wave_drag_coeff = 0.0, suction_coeff = 0.0, pitch_moment_coeff = 0.0;  ///< [-]
  double decay_length = 1.0;  ///< [m]
};

/// Open-water curves: a polynomial in J (the Wageningen B-series collapsed at the blade count, area and
/// pitch ratios) or a table of (J, KT, KQ) interpolated linearly.
struct PropellerCurves {
  std::vector<double> kt_poly, kq_poly;             ///< coefficient of J^k at [k]
  std::vector<double> table_j, table_kt, table_kq;  ///< table (used when non-empty)
  double j_max = 1.5;                               ///< J is clamped to [0, j_max] (end of the curves)
};

struct Propulsion {
  // Propellers
  double diameter = 0.7;        ///< [m]
  int rotors = 1;               ///< propellers on the shaft line(s), each with the curves below
  bool contra_rotating = true;  ///< torques cancel in roll; otherwise the reaction acts on the vehicle
  PropellerCurves curves;
  double wake_fraction = 0.2, thrust_deduction = 0.15;  ///< w, t [-]
  double crossflow_loss = 0.0;  ///< thrust x (1 - k sin^2 beta_drift) [-]
  Eigen::Vector3d position_b = Eigen::Vector3d::Zero();  ///< thrust line point [m]
  // Engine and shaft
  std::vector<double> power_rpm, power_max;  ///< engine maximum power against engine rpm [rpm], [W]
  double gear_ratio = 2.7;       ///< engine rev / propeller rev [-]
  double efficiency = 0.95;      ///< shaft and gearbox [-]
  double shaft_inertia = 5.0;    ///< referred to the propeller shaft [kg m^2]
  // Governor: PI on engine rpm -> rack in [0, 1]
  double rpm_setpoint = 2400.0;  ///< engine [rpm]
  double governor_kp = 0.002, governor_ki = 0.004;  ///< per rpm, per rpm s
  double limited_tolerance = 0.0;  ///< power limited: rack at 1 and rpm below (1 - tol) of the set point
  // Fuel burn
  double specific_fuel_consumption = 0.25 / 3.6e6;  ///< [kg/J] (0.25 kg/kWh)
};

/// A variable ballast tank: floods (+) or vents (-) at a rate for a duration from a schedule.
struct BallastTank {
  std::string name;
  Eigen::Vector3d position_b = Eigen::Vector3d::Zero();  ///< centroid of its water [m]
  double capacity = 0.0;      ///< [m^3]
  double initial = 0.0;       ///< water at t = 0 [m^3]
  struct Command {
    double start = 0.0, duration = 0.0, rate = 0.0;  ///< [s], [s], [m^3/s] (+ flood, - vent)
  };
  std::vector<Command> schedule;
  /// The schedule's net flow, cut where the tank fills or empties (model/tank_flow.hpp): built with the
  /// tank, and what the run's derivative follows.
  struct Flow {
    double start = 0.0, end = 0.0, rate = 0.0;  ///< [s], [s], [m^3/s]
  };
  std::vector<Flow> flow;
};

/// Collapsible fuel bags in a free-flooding space: a bag of volume V holds fuel (SG from config) and sea
/// water replaces what burns, so the contents' mass is V (f rho_fuel + (1 - f) rho).
struct FuelBags {
  double volume = 0.0;          ///< [m^3]
  double initial_fill = 0.5;    ///< [-]
  double fuel_density = 800.0;  ///< [kg/m^3]
  Eigen::Vector3d position_b = Eigen::Vector3d::Zero();  ///< centroid of the contents [m]
};

/// The channels of the vehicle autopilot; allocation columns are in this order.
enum Channel { kChRoll = 0, kChPitch = 1, kChDepth = 2, kChYaw = 3, kChannels = 4 };

struct Vehicle {
  // Fixed mass: dry vehicle, entrained water and fixed ballast.
  double fixed_mass = 0.0;                                ///< [kg]
  Eigen::Vector3d fixed_cg_b = Eigen::Vector3d::Zero();    ///< [m]
  Eigen::Matrix3d fixed_inertia_cg = Eigen::Matrix3d::Zero();  ///< about its own CG [kg m^2]
  double hull_volume = 0.0;                               ///< displaced by the hull (mast apart) [m^3]
  Eigen::Matrix<double, 6, 6> added_mass = Eigen::Matrix<double, 6, 6>::Zero();  ///< general, symmetric
  /// The mast's strip added mass is taken at each evaluation's immersion (physics/mast.hpp) on top of
  /// `added_mass` (added_mass.from_strips); false: `added_mass` is the whole, as given.
  bool mast_strips = false;
  Eigen::Vector3d tow_point_b = Eigen::Vector3d::Zero();  ///< [m]
  Hull hull;
  Mast mast;
  NearSurface near_surface;
  std::vector<LiftingSurface> surfaces;                   ///< planes and rudders
  Eigen::Matrix<double, Eigen::Dynamic, kChannels> allocation;  ///< deflection per unit channel command
  Propulsion propulsion;
  std::vector<BallastTank> tanks;
  FuelBags fuel;
  // Autopilot
  double depth_setpoint = 3.0, pitch_setpoint = 0.0, roll_setpoint = 0.0;  ///< [m], [rad]
  std::vector<Pid> loops;  ///< per Channel
  bool control_enabled = true;
  Guidance guidance;
  // Loss of control: the case is stopped and recorded as lost_control.
  double roll_limit = 1.0;      ///< [rad]
  double broach_depth = 0.0;    ///< hull-axis depth at which the hull breaks the surface [m]
  /// The mast's top deeper than this is loss of control: the diesel breathes through the mast [m].
  double mast_top_limit = 0.0;
  double inertia_scale = 1.0;   ///< multiplies the whole mass matrix, not the Coriolis terms (1e6: the infinitely large vehicle limit; docs/config.md)
  int surface_count() const { return static_cast<int>(surfaces.size()); }
};

}  // namespace towsim
