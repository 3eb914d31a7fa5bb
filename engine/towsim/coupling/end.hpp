// The two ends of the cable, seen by the tension solve only through their mobility at the end joint:
//   a_end = b + W f,   f the cable's force on the end joint (+T_1 e_1 at joint 0, -T_N e_N at joint N).
// The same functions serve joint 0 and joint N:
//   prescribed point  W = 0, b = the prescribed acceleration (the infinitely large tow vehicle)
//   anchor            W = 0, b = 0
//   point body        W = M^-1, b = W F (sphere, or a bare free end: the half link's own mass and load)
//   6-DOF body        W = J A^-1 J^T, b = J nudot_free + bias, with A = M_body + J^T M_j J the body's mass
//                     matrix plus the half link lumped on it, J the 3x6 map of body velocity to tow-point
//                     velocity, nudot_free = A^-1 (tau + J^T (F_j - M_j bias)) and bias = R (w x (v + w x r_t))
// after which the body's acceleration is nudot = nudot_free + A^-1 J^T f.
#pragma once
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "towsim/model/model.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim {

using Mat36 = Eigen::Matrix<double, 3, 6>;

struct BodyPose {
  Eigen::Vector3d r_o = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec6 nu = Vec6::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
};

/// Everything calc_derivative knows of one end during an evaluation.
struct EndState {
  Eigen::Vector3d r = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();  ///< end joint NED
  // 6-DOF body
  BodyPose pose;
  Eigen::Vector3d tow_b = Eigen::Vector3d::Zero();  ///< tow point, body [m]
  Mat6 M = Mat6::Zero();   ///< body mass matrix with added mass (without the lumped link)
  const Mat6* M_inv = nullptr;  ///< M's inverse when it is constant (the towfish's); else M is factored here
  Eigen::LLT<Mat6> M_llt;
  Vec6 tau = Vec6::Zero(); ///< every non-cable load
  Mat36 J = Mat36::Zero();
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  // The body with the end joint's lumped mass M_j carried at its tow point has A = M + J^T M_j J. By
  // Woodbury, with P = M^-1 J^T and Q = (I + M_j J P)^-1: A^-1 J^T = P Q and J A^-1 J^T = J P Q.
  Eigen::Matrix<double, 6, 3> P = Eigen::Matrix<double, 6, 3>::Zero();
  Eigen::Matrix3d Q = Eigen::Matrix3d::Identity();
  Vec6 nudot_free = Vec6::Zero(), nudot = Vec6::Zero();
  // Mobility
  Eigen::Matrix3d W = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
};

/// Pose of a body whose 13-slot block starts at `offset`.
BodyPose body_pose(const Eigen::Ref<const Eigen::VectorXd>& x, int offset);

/// End joint position and velocity from the end's kind (the prescribed case takes tp_p, tp_v).
void end_kinematics(const CableEnd& end, const BodySlots& slots, const Eigen::Ref<const Eigen::VectorXd>& x,
                    EndState& es);

/// The tow point's body-fixed position of a 6-DOF end.
const Eigen::Vector3d& end_tow_point(const CableEnd& end);

/// Fills W and b (and, for a body, J, bias, P, Q, nudot_free) from the end's lumped link mass M_j and load F_j.
/// For a prescribed end, es.b must hold the prescribed acceleration on entry.
void end_mobility(const CableEnd& end, const Environment& env, const Eigen::Matrix3d& M_j,
                  const Eigen::Vector3d& F_j, EndState& es);

/// A 6-DOF end's body acceleration under the cable force f (NED) at its tow point.
inline Vec6 body_acceleration(const EndState& es, const Eigen::Vector3d& f) {
  return es.nudot_free + es.P * (es.Q * f);
}

/// Writes the pose derivatives (position, quaternion with a pull back to |q| = 1, nudot) of a body block.
void write_pose_derivative(const Eigen::Ref<const Eigen::VectorXd>& x, int offset, const EndState& es,
                           Eigen::Ref<Eigen::VectorXd> xdot);

}  // namespace towsim
