#include "vins/lins/nav_state.hpp"

#include "vins/lins/so3.hpp"

namespace vins::lins {

NavState NavState::BoxPlus(const StateVec& dx) const {
  NavState r = *this;
  r.R_w_b = R_w_b * Exp(dx.segment<3>(kIdxRot));
  r.p_w += dx.segment<3>(kIdxPos);
  r.v_w += dx.segment<3>(kIdxVel);
  r.bg += dx.segment<3>(kIdxBg);
  r.ba += dx.segment<3>(kIdxBa);
  r.g_w += dx.segment<3>(kIdxGrav);
  return r;
}

StateVec NavState::BoxMinus(const NavState& y) const {
  StateVec d;
  d.segment<3>(kIdxRot) = Log(y.R_w_b.transpose() * R_w_b);
  d.segment<3>(kIdxPos) = p_w - y.p_w;
  d.segment<3>(kIdxVel) = v_w - y.v_w;
  d.segment<3>(kIdxBg) = bg - y.bg;
  d.segment<3>(kIdxBa) = ba - y.ba;
  d.segment<3>(kIdxGrav) = g_w - y.g_w;
  return d;
}

Eigen::Isometry3d NavState::T_w_b() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_w_b;
  T.translation() = p_w;
  return T;
}

std::string ImuNoise::Validate() const {
  if (!(acc_noise_density > 0) || !(gyro_noise_density > 0))
    return "imu noise densities must be > 0";
  if (!(acc_bias_walk >= 0) || !(gyro_bias_walk >= 0) || !(gravity_walk >= 0))
    return "imu bias walks must be >= 0";
  return "";
}

NavState Propagate(const NavState& x, const Eigen::Vector3d& acc_b, const Eigen::Vector3d& gyro_b,
                   double dt, StateCov* F) {
  const Eigen::Vector3d w = gyro_b - x.bg;
  const Eigen::Vector3d a = acc_b - x.ba;
  const Eigen::Vector3d a_w = x.R_w_b * a + x.g_w;
  NavState y = x;
  y.t = x.t + dt;
  y.R_w_b = x.R_w_b * Exp(w * dt);
  y.p_w = x.p_w + x.v_w * dt + 0.5 * a_w * dt * dt;
  y.v_w = x.v_w + a_w * dt;
  if (F) {
    // d(dtheta)/dt = -[w]x dtheta - dbg ; d(dv)/dt = -R [a]x dtheta - R dba + dg ; dp' = dv
    F->setIdentity();
    F->block<3, 3>(kIdxRot, kIdxRot) = Exp(-w * dt);
    F->block<3, 3>(kIdxRot, kIdxBg) = -Eigen::Matrix3d::Identity() * dt;
    F->block<3, 3>(kIdxPos, kIdxVel) = Eigen::Matrix3d::Identity() * dt;
    F->block<3, 3>(kIdxPos, kIdxRot) = -0.5 * x.R_w_b * Skew(a) * dt * dt;
    F->block<3, 3>(kIdxPos, kIdxBa) = -0.5 * x.R_w_b * dt * dt;
    F->block<3, 3>(kIdxPos, kIdxGrav) = 0.5 * Eigen::Matrix3d::Identity() * dt * dt;
    F->block<3, 3>(kIdxVel, kIdxRot) = -x.R_w_b * Skew(a) * dt;
    F->block<3, 3>(kIdxVel, kIdxBa) = -x.R_w_b * dt;
    F->block<3, 3>(kIdxVel, kIdxGrav) = Eigen::Matrix3d::Identity() * dt;
  }
  return y;
}

StateCov ProcessNoise(const ImuNoise& n, double dt) {
  StateCov Q = StateCov::Zero();
  const double sg2 = n.gyro_noise_density * n.gyro_noise_density;
  const double sa2 = n.acc_noise_density * n.acc_noise_density;
  Q.block<3, 3>(kIdxRot, kIdxRot).diagonal().setConstant(sg2 * dt);
  Q.block<3, 3>(kIdxVel, kIdxVel).diagonal().setConstant(sa2 * dt);
  Q.block<3, 3>(kIdxPos, kIdxPos).diagonal().setConstant(0.25 * sa2 * dt * dt * dt);
  Q.block<3, 3>(kIdxBg, kIdxBg).diagonal().setConstant(n.gyro_bias_walk * n.gyro_bias_walk * dt);
  Q.block<3, 3>(kIdxBa, kIdxBa).diagonal().setConstant(n.acc_bias_walk * n.acc_bias_walk * dt);
  Q.block<3, 3>(kIdxGrav, kIdxGrav).diagonal().setConstant(n.gravity_walk * n.gravity_walk * dt);
  return Q;
}

Eigen::Matrix3d TiltErrorPerAccBias(const Eigen::Vector3d& f_b) {
  return Skew(f_b) / f_b.squaredNorm();  // A = [f_b]x / |f_b|^2 (header)
}

}  // namespace vins::lins
