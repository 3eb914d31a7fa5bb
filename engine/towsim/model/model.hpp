// The immutable model: every parameter of one run, in SI units and radians, built once from a validated
// configuration (towsim/config/load_model.hpp) and const afterwards. Components read it; none stores state.
//
// Frames: NED inertial axes (x north, y east, z down); body axes x forward, y starboard, z down.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "towsim/model/state_layout.hpp"
#include "towsim/model/surface.hpp"
#include "towsim/model/vehicle.hpp"

namespace towsim {

struct Environment {
  double rho = 1025.0;                                 ///< water density [kg/m^3]
  double g = 9.81;                                     ///< gravity [m/s^2]
  Eigen::Vector3d current_n = Eigen::Vector3d::Zero();  ///< uniform current, NED [m/s]
  bool fluid_loads = true;                             ///< false: no drag, lift or added mass (energy tests)
};

/// Cable loading law. Bare: normal drag 1/2 rho C_n d |u_n| u_n, tangential 1/2 rho C_t (pi d) |u_t| u_t
/// (the WHOI Cable convention). Faired: the same forms with C_n on the fairing thickness and a side force
/// 1/2 rho C_s d |u_n| (e x u_n) normal to both the link and the cross-flow.
struct CableLoading {
  enum class Law { bare, faired } law = Law::bare;
  double normal_drag_coeff = 1.5;      ///< C_n [-]
  double tangential_drag_coeff = 0.01;  ///< C_t [-]
  double reference_diameter = 0.0;      ///< d for normal drag and side force [m]
};

struct Cable {
  std::vector<double> link_length;  ///< L_k, k = 1..N stored at [k-1] [m]
  std::vector<double> inv_length_sq;  ///< 1 / L_k^2, derived [1/m^2]
  double diameter = 0.0;            ///< [m]
  double mass_per_length = 0.0;     ///< [kg/m]
  double added_mass_per_length = 0.0;  ///< normal to the link [kg/m]
  double wet_weight_per_length = 0.0;  ///< weight minus buoyancy [N/m]
  CableLoading loading;
  int links() const { return static_cast<int>(link_length.size()); }
  double scope() const;
};

struct TowfishControl {
  double depth_setpoint = 0.0;  ///< [m]
  double pitch_setpoint = 0.0;  ///< [rad]
  double roll_setpoint = 0.0;   ///< [rad]
  Pid depth;  ///< -> depressor wing
  Pid pitch;  ///< -> tail fins, pitch channel
  Pid roll;   ///< -> tail fins, roll channel
  Pid yaw;    ///< sideslip hold -> tail fins, yaw channel (kp on beta, kd on r)
  bool enabled = true;
  /// Gain schedule of the fin loops (pitch, roll, yaw): their proportional and derivative terms scaled by
  /// (schedule_speed / u)^2, u the speed through the water, with the factor's top corner rounded at
  /// schedule_max (pid.hpp, soft_limit), so that a fin's moment per unit of error stays what it is at
  /// schedule_speed. 0: no schedule. The integrals and the depth loop are not scheduled.
  double schedule_speed = 0.0;  ///< [m/s]
  double schedule_max = 4.0;
};

/// Rigid towfish (Aurora class). Body origin at the centre of buoyancy.
struct Towfish {
  double mass = 0.0;                                    ///< rigid-body mass [kg]
  double displaced_volume = 0.0;                        ///< [m^3]
  Eigen::Vector3d cg_b = Eigen::Vector3d::Zero();        ///< centre of gravity, body [m]
  Eigen::Matrix3d inertia_cg = Eigen::Matrix3d::Zero();  ///< about the CG, body axes [kg m^2]
  Eigen::Matrix<double, 6, 6> added_mass = Eigen::Matrix<double, 6, 6>::Zero();  ///< symmetric, positive [kg, kg m, kg m^2]
  Eigen::Vector3d tow_point_b = Eigen::Vector3d::Zero();  ///< [m]
  Hull hull;
  std::vector<LiftingSurface> surfaces;  ///< surface 0 is the depressor wing
  Eigen::Matrix<double, Eigen::Dynamic, 3> fin_mixing;  ///< fin deflection per unit (roll, pitch, yaw) command
  TowfishControl control;
  // Derived in the loader
  Eigen::Matrix<double, 6, 6> mass_rb = Eigen::Matrix<double, 6, 6>::Zero();  ///< about the origin
  Eigen::Matrix<double, 6, 6> mass_total = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 6> mass_total_inv = Eigen::Matrix<double, 6, 6>::Zero();  ///< constant: no factorization per evaluation
  int fins() const { return static_cast<int>(surfaces.size()) - 1; }
};

/// A point body at the cable's end (the oracle's sphere): mass, added mass, wet weight, isotropic drag.
struct SphereBody {
  double mass = 0.0, added_mass = 0.0;  ///< [kg]
  double wet_weight = 0.0;              ///< [N]
  double drag_coeff = 0.0, area = 0.0;  ///< C_d [-] on A [m^2]
};

/// One end of the cable. Both ends are a choice of the same kinds; the tension solve sees each only through
/// its mobility (coupling/end.hpp). Top: prescribed (the infinitely large tow vehicle), vehicle (the RMV) or
/// anchor. Bottom: free (bare cable end), sphere, towfish or anchor.
struct CableEnd {
  enum class Type { prescribed, vehicle, towfish, sphere, anchor, free } type = Type::free;
  SphereBody sphere;
  Towfish towfish;
  Vehicle vehicle;
  Eigen::Vector3d anchor_n = Eigen::Vector3d::Zero();  ///< anchor position [m]
  bool is_body() const { return type == Type::vehicle || type == Type::towfish; }
  bool is_point() const { return type == Type::sphere || type == Type::free; }
};

/// Prescribed tow-point motion (the infinitely large tow vehicle).
struct TowPointMotion {
  enum class Kind { straight, turn, table } kind = Kind::straight;
  Eigen::Vector3d start_n = Eigen::Vector3d::Zero();  ///< position at t = 0 [m]
  double speed = 0.0;        ///< [m/s]
  double heading = 0.0;      ///< initial course [rad]
  double turn_start = 0.0;   ///< straight until this time [s]
  double turn_radius = 0.0;  ///< [m]
  double turn_sign = 1.0;    ///< +1 starboard (clockwise seen from above), -1 port
  double turn_angle = 0.0;   ///< turn this many rad, then straight again (0: keep turning)
  // Table: times and positions; velocities if given, otherwise a natural cubic spline.
  std::vector<double> table_t;
  std::vector<Eigen::Vector3d> table_p, table_v;
  bool table_has_velocity = false;
};

struct Initial {
  enum class Shape { trim, straight, arc } shape = Shape::trim;
  double straight_angle = 0.0;  ///< straight: angle below the horizontal, trailing aft [rad]
  double arc_sag_side = 1.0;    ///< arc: +1 bows downward
};

struct Simulation {
  enum class Method { rk4, dopri5, ros2, esdirk3 } method = Method::rk4;
  double duration = 0.0;        ///< [s]
  double step = 0.01;           ///< fixed step, or initial step for adaptive [s]
  double rel_tol = 1e-6, abs_tol = 1e-6;  ///< dopri5 and esdirk3 (whose defaults differ, load_model.cpp)
  double max_step = 1.0;        ///< [s]
  bool resolve_unstable_modes = true;  ///< esdirk3: hold the steps to resolve the initial state's unstable modes
  bool adaptive() const { return method == Method::dopri5 || method == Method::esdirk3; }
  int jacobian_refresh = 1;     ///< ros2: rebuild the implicit-drag solve every this many steps
  double constraint_rate = 5.0;  ///< Baumgarte rate for link-length drift [1/s]
  double drift_limit = 1e-3;    ///< largest |length error| / L before the run is stopped [-]
  double output_rate = 10.0;    ///< [Hz]
  double shape_interval = 10.0;  ///< cable shape snapshots every [s]
  double towfish_roll_limit = 60.0 * 3.14159265358979323846 / 180.0;  ///< loss of control beyond this towfish roll [rad]
  double towfish_min_speed = 0.3;      ///< loss of control below this towfish speed through water [m/s]
  /// Loss of control when a towed towfish under depth control, once within this of its depth set point,
  /// strays further from it (its wing cannot hold it) [m]
  double towfish_depth_error = 10.0;
};

struct Model {
  std::string name;
  Environment env;
  Cable cable;
  CableEnd top;            ///< joint 0
  CableEnd bottom;         ///< joint N
  bool docked = false;     ///< zero scope: the bottom towfish carried rigidly on the top vehicle (no cable)
  TowPointMotion tow;      ///< the prescribed top end's motion
  Initial initial;
  Simulation sim;
  Phases phases;           ///< how samples are put in level, turn and transition phases
  StateLayout layout;
  std::string config_text;  ///< the resolved configuration, stored with every output
};

/// The state layout of a model's ends and cable (state_layout.hpp).
StateLayout make_layout(const Model& m);

}  // namespace towsim
