// IMU propagation of LINS against simulated truth, and the transition Jacobian vs numerical
// differentiation.
#include <gtest/gtest.h>

#include <random>

#include "vins/sim/simulator.hpp"
#include "vins/lins/nav_state.hpp"
#include "vins/lins/so3.hpp"

namespace vins::lins {
namespace {

TEST(LinsPropagation, TransitionJacobianMatchesNumerical) {
  NavState x;
  x.R_w_b = Exp(Eigen::Vector3d(0.2, -0.1, 0.7));
  x.p_w = Eigen::Vector3d(1, 2, 3);
  x.v_w = Eigen::Vector3d(0.5, -0.3, 0.1);
  x.bg = Eigen::Vector3d(0.01, -0.02, 0.005);
  x.ba = Eigen::Vector3d(0.05, 0.02, -0.03);
  const Eigen::Vector3d acc(0.3, -0.2, 9.7), gyro(0.1, 0.3, -0.2);
  const double dt = 0.01;
  StateCov F;
  const NavState y = Propagate(x, acc, gyro, dt, &F);
  const double h = 1e-6;
  for (int k = 0; k < kStateDim; ++k) {
    StateVec e = StateVec::Zero();
    e[k] = h;
    const StateVec num = Propagate(x.BoxPlus(e), acc, gyro, dt).BoxMinus(y) / h;
    for (int r = 0; r < kStateDim; ++r)
      EXPECT_NEAR(F(r, k), num[r], 2e-5) << "row " << r << " col " << k;
  }
}

TEST(LinsPropagation, DeadReckoningOnIdealSimulatedImuFollowsTruth) {
  // The quadruped simulator's ideal torso IMU (no errors, own clock) integrated from the true
  // initial state must follow the true trajectory: checks frames, gravity and clock handling.
  sim::SimConfig cfg;
  cfg.torso_imu.enable_errors = false;
  cfg.foot_imu.enable_errors = false;
  sim::SessionSpec session;
  session.name = "dr";
  session.seed = 3;
  session.route.waypoints_w = {{0, 0}, {8, 0}, {8, 6}};
  session.route.still_start_s = 1.0;
  session.route.still_end_s = 0.5;
  session.route.schedule = {{Gait::kWalk, 14.0, 0.7, 0.0}};
  const Recording rec = sim::SimulateSession(cfg, session);
  const sim::Trajectory traj = sim::BuildSessionTrajectory(cfg, session);
  const ImuStream& imu = rec.torso;
  const ClockMap clk = rec.truth->torso_clock;
  auto tau_of = [&](double t) { return (t - clk.offset_s) / (1 + clk.drift_ppm * 1e-6); };
  Eigen::Index k = 0;
  while (tau_of(imu.t[k]) < 0.5) ++k;
  const sim::TorsoState s0 = traj.Torso(tau_of(imu.t[k]));
  NavState x;
  x.t = imu.t[k];
  x.R_w_b = s0.q_w_b.toRotationMatrix();
  x.p_w = s0.p_w;
  x.v_w = s0.v_w;
  const double t_stop = imu.t[k] + 10.0;
  for (; k + 1 < imu.size() && imu.t[k + 1] < t_stop; ++k) {
    // Midpoint of consecutive samples (the ideal stream is sampled, not held).
    const Eigen::Vector3d a = 0.5 * (imu.acc.row(k) + imu.acc.row(k + 1)).transpose();
    const Eigen::Vector3d w = 0.5 * (imu.gyro.row(k) + imu.gyro.row(k + 1)).transpose();
    x = Propagate(x, a, w, imu.t[k + 1] - imu.t[k]);
  }
  const sim::TorsoState s1 = traj.Torso(tau_of(imu.t[k]));
  EXPECT_LT((x.p_w - s1.p_w).norm(), 0.10) << "estimated " << x.p_w.transpose() << " true " << s1.p_w.transpose();
  EXPECT_LT(Log(x.R_w_b.transpose() * s1.q_w_b.toRotationMatrix()).norm(), 0.01);
  EXPECT_GT((s1.p_w - s0.p_w).norm(), 5.0);  // it really moved
}

}  // namespace
}  // namespace vins::lins

namespace vins::lins {
namespace {

// The still-start ambiguity behind the correlated initial covariance: aligned from
// f = R^T g e_z + b_a as if b_a = 0, the true up direction is the aligned one rotated by
// dtheta = A b_a, i.e. R^T e_z = Exp(-dtheta) f^ ~ f^ + f^ x dtheta (right perturbation).
TEST(LinsInit, TiltErrorFollowsTheAccelerometerBias) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.5 * u(rng), 0.5 * u(rng), 3 * u(rng)));  // tilted, any heading
    const Eigen::Vector3d b(0.06 * u(rng), 0.06 * u(rng), 0.06 * u(rng));                  // ~6 mg
    const Eigen::Vector3d f = R.transpose() * Eigen::Vector3d(0, 0, 9.81) + b;
    const Eigen::Vector3d fh = f.normalized();
    const Eigen::Vector3d dtheta = TiltErrorPerAccBias(f) * b;
    const Eigen::Vector3d up_true = R.transpose() * Eigen::Vector3d::UnitZ();
    EXPECT_LT((fh + fh.cross(dtheta) - up_true).norm(), 1e-4);   // second order in |b|/g
    const double b_perp = (b - b.dot(fh) * fh).norm();
    EXPECT_GT((fh - fh.cross(dtheta) - up_true).norm(), 1.9 * b_perp / 9.81 - 1e-4);  // the opposite sign is wrong
    EXPECT_LT(std::abs(dtheta.dot(fh)), 1e-12);                  // no heading part
  }
}

}  // namespace
}  // namespace vins::lins
