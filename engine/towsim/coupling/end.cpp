#include "towsim/coupling/end.hpp"

#include <Eigen/LU>

namespace towsim {

using Eigen::Matrix3d;
using Eigen::Vector3d;

BodyPose body_pose(const Eigen::Ref<const Eigen::VectorXd>& x, int o) {
  BodyPose p;
  p.r_o = x.segment<3>(o);
  p.q = Eigen::Quaterniond(x[o + 3], x[o + 4], x[o + 5], x[o + 6]).normalized();
  p.nu = x.segment<6>(o + 7);
  p.R = p.q.toRotationMatrix();
  return p;
}

const Vector3d& end_tow_point(const CableEnd& end) {
  return end.type == CableEnd::Type::vehicle ? end.vehicle.tow_point_b : end.towfish.tow_point_b;
}

void end_kinematics(const CableEnd& end, const BodySlots& slots, const Eigen::Ref<const Eigen::VectorXd>& x,
                    EndState& es) {
  switch (end.type) {
    case CableEnd::Type::vehicle:
    case CableEnd::Type::towfish: {
      if (!slots.present()) break;  // docked: carried by the top body
      es.pose = body_pose(x, slots.pose);
      es.tow_b = end_tow_point(end);
      const Vector3d w = es.pose.nu.tail<3>();
      es.r = es.pose.r_o + es.pose.R * es.tow_b;
      es.v = es.pose.R * (es.pose.nu.head<3>() + w.cross(es.tow_b));
      break;
    }
    case CableEnd::Type::anchor:
      es.r = end.anchor_n;
      es.v.setZero();
      break;
    case CableEnd::Type::prescribed:
    case CableEnd::Type::sphere:
    case CableEnd::Type::free:
      break;  // the caller fills r, v (prescribed motion, or the joint's own state)
  }
}

void end_mobility(const CableEnd& end, const Environment& env, const Matrix3d& M_j, const Vector3d& F_j,
                  EndState& es) {
  switch (end.type) {
    case CableEnd::Type::prescribed:
      es.W.setZero();
      break;
    case CableEnd::Type::anchor:
      es.W.setZero();
      es.b.setZero();
      break;
    case CableEnd::Type::free:
    case CableEnd::Type::sphere: {
      Matrix3d M = M_j;
      Vector3d F = F_j;
      if (end.type == CableEnd::Type::sphere) {
        const SphereBody& b = end.sphere;
        M += (b.mass + (env.fluid_loads ? b.added_mass : 0.0)) * Matrix3d::Identity();
        F.z() += b.wet_weight;
        if (env.fluid_loads) {
          const Vector3d u = es.v - env.current_n;
          F -= 0.5 * env.rho * b.drag_coeff * b.area * u.norm() * u;
        }
      }
      es.W = M.inverse();
      es.b = es.W * F;
      break;
    }
    case CableEnd::Type::vehicle:
    case CableEnd::Type::towfish: {
      const Vector3d& rt = es.tow_b;
      const Vector3d w = es.pose.nu.tail<3>();
      es.J.leftCols<3>() = es.pose.R;
      es.J.rightCols<3>() = -es.pose.R * skew(rt);
      es.bias = es.pose.R * w.cross(es.pose.nu.head<3>() + w.cross(rt));
      // A = M + J^T M_j J by Woodbury (end.hpp): only 3x3 systems beyond M^-1, which is the model's when
      // constant. A^-1 g = y - P Q M_j J y with y = M^-1 g (M symmetric, so P^T g = J y).
      const Vec6 g = es.tau + es.J.transpose() * (F_j - M_j * es.bias);
      Vec6 y;
      if (es.M_inv) {
        es.P = *es.M_inv * es.J.transpose();
        y = *es.M_inv * g;
      } else {
        es.M_llt.compute(es.M);
        // Column by column: Eigen solves a 6 x 3 right-hand side with its general (blocked) kernel, at
        // five times the cost of three vector solves.
        for (int c = 0; c < 3; ++c) es.P.col(c) = es.M_llt.solve(es.J.row(c).transpose());
        y = es.M_llt.solve(g);
      }
      const Matrix3d W0 = es.J * es.P;
      es.Q = (Matrix3d::Identity() + M_j * W0).inverse();
      es.nudot_free = y - es.P * (es.Q * (M_j * (es.J * y)));
      es.W = W0 * es.Q;
      es.b = es.J * es.nudot_free + es.bias;
      break;
    }
  }
}

void write_pose_derivative(const Eigen::Ref<const Eigen::VectorXd>& x, int o, const EndState& es,
                           Eigen::Ref<Eigen::VectorXd> xdot) {
  const BodyPose& p = es.pose;
  xdot.segment<3>(o) = p.R * p.nu.head<3>();
  const Vector3d w = p.nu.tail<3>();
  const Eigen::Quaterniond& q = p.q;
  // qdot = 1/2 q (x) (0, w), plus a pull back to |q| = 1.
  const double k = 1.0 - x.segment<4>(o + 3).squaredNorm();
  xdot[o + 3] = 0.5 * (-q.x() * w.x() - q.y() * w.y() - q.z() * w.z()) + k * x[o + 3];
  xdot[o + 4] = 0.5 * (q.w() * w.x() + q.y() * w.z() - q.z() * w.y()) + k * x[o + 4];
  xdot[o + 5] = 0.5 * (q.w() * w.y() + q.z() * w.x() - q.x() * w.z()) + k * x[o + 5];
  xdot[o + 6] = 0.5 * (q.w() * w.z() + q.x() * w.y() - q.y() * w.x()) + k * x[o + 6];
  xdot.segment<6>(o + 7) = es.nudot;
}

}  // namespace towsim
