#pragma once
// SO(3) helpers for the strapdown INS (Eigen only). Conventions: Hamilton quaternions,
// q_w_b rotates body-frame vectors into the world frame; Exp is the exponential map of so(3).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace vins::ins {

/// [v]x such that Skew(a) * b == a.cross(b).
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// Exp: rotation vector -> unit quaternion (exact; Taylor series near zero).
inline Eigen::Quaterniond ExpQuat(const Eigen::Vector3d& theta) {
  const double a2 = theta.squaredNorm();
  if (a2 < 1e-2) {
    // Below 0.1 rad (every IMU sample of a foot at 200 Hz below 20 rad/s): Taylor series of
    // cos(a/2) and sin(a/2)/a to a^4; the first omitted terms are < 2.2e-11 relative.
    const double a4 = a2 * a2;
    const double c = 1.0 - a2 / 8.0 + a4 / 384.0;
    const double s = 0.5 - a2 / 48.0 + a4 / 3840.0;
    return Eigen::Quaterniond(c, s * theta.x(), s * theta.y(), s * theta.z());
  }
  const double a = std::sqrt(a2);
  const double s = std::sin(0.5 * a) / a;
  return Eigen::Quaterniond(std::cos(0.5 * a), s * theta.x(), s * theta.y(), s * theta.z());
}

/// Log: unit quaternion -> rotation vector (angle in [0, pi]).
inline Eigen::Vector3d LogQuat(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.w() < 0 ? Eigen::Quaterniond(-q_in.coeffs()) : q_in;
  const double n = q.vec().norm();
  if (n < 1e-12) return 2.0 * q.vec();
  return 2.0 * std::atan2(n, q.w()) / n * q.vec();
}

/// Right Jacobian of SO(3): Exp(phi + d) ~ Exp(phi) Exp(Jr(phi) d) (Barfoot, State Estimation, eq. 7.77).
inline Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& phi) {
  const double a2 = phi.squaredNorm();
  const Eigen::Matrix3d K = Skew(phi);
  // Series to second order below 0.1 rad (next term a^4/120 < 1e-6): the per-sample case.
  if (a2 < 1e-2) return Eigen::Matrix3d::Identity() - 0.5 * K + K * K / 6.0;
  const double a = std::sqrt(a2);
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(a)) / a2 * K +
         (a - std::sin(a)) / (a2 * a) * K * K;
}

/// Yaw (heading about world z) of a body->world rotation, ZYX convention [rad]: the heading of
/// the body x axis.
inline double YawOf(const Eigen::Quaterniond& q_w_b) {
  const Eigen::Matrix3d R = q_w_b.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

/// Heading of the body axis `axis_b` in the world, atan2(v_y, v_x) with v = R axis_b [rad].
/// Well defined while that axis stays away from vertical: for a calf-mounted IMU whose x axis
/// runs along the calf, the lateral axis (YawOf, the x heading, flips as the calf passes upright).
inline double HeadingOf(const Eigen::Quaterniond& q_w_b, const Eigen::Vector3d& axis_b) {
  const Eigen::Vector3d v = q_w_b * axis_b;
  return std::atan2(v.y(), v.x());
}

}  // namespace vins::ins
