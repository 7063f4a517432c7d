// LINS's still-start initialization: where the covariance puts the one unknown a still start
// cannot split (the accelerometer bias against roll/pitch, or against the gravity direction).
#include <gtest/gtest.h>

#include "vins/lins/lins_odometry.hpp"
#include "vins/lins/so3.hpp"

namespace vins::lins {
namespace {

struct StillStart {
  Eigen::Matrix3d R_w_b;   ///< true attitude
  Eigen::Vector3d b_a;     ///< true accelerometer bias [m/s^2]
};

struct Init {
  NavState x;
  StateCov P;
};

/// Initializes LINS on 2 s of noise-free still IMU data and an empty first sweep.
Init Initialized(const LinsConfig& cfg, const StillStart& s) {
  LinsOdometry lins(cfg);
  const Eigen::Vector3d f = s.R_w_b.transpose() * Eigen::Vector3d(0, 0, cfg.gravity_mps2) + s.b_a;
  for (int k = 0; k <= 400; ++k) lins.AddImu({0.005 * k, f, Eigen::Vector3d(1e-3, -2e-3, 5e-4)});
  RawScan scan;
  scan.t0 = 1.5;
  scan.duration_s = 0.1;
  const ScanResult r = lins.ProcessScan(scan);
  EXPECT_TRUE(r.has_pose);
  return {lins.state(), lins.covariance()};
}

StillStart Tilted() { return {Exp(Eigen::Vector3d(0.08, -0.05, 0.9)), Eigen::Vector3d(0.04, -0.03, 0.02)}; }

TEST(LinsInit, GravityPriorMovesTheGravityDirectionWithTheBias) {
  LinsConfig cfg;
  cfg.init.tilt_uncertainty_in = "gravity";
  cfg.init.gravity_release_turn_deg = 0;  // the split from the start
  const Init init = Initialized(cfg, Tilted());
  const StateCov& P = init.P;
  const Eigen::Matrix3d R = init.x.R_w_b;
  const Eigen::Matrix3d S = P.block<3, 3>(kIdxBa, kIdxBa);
  // The first attitude defines the world: exact in it.
  const Eigen::Matrix3d P_rr = P.block<3, 3>(kIdxRot, kIdxRot), P_gg = P.block<3, 3>(kIdxGrav, kIdxGrav);
  EXPECT_LT(P_rr.norm(), 1e-7);
  // Gravity's horizontal part is as uncertain as the bias seen in the world: Pi_h R S R^T Pi_h.
  Eigen::Matrix3d Pi = Eigen::Matrix3d::Identity();
  Pi(2, 2) = 0;
  EXPECT_LT((P_gg - Pi * R * S * R.transpose() * Pi).norm(), 1e-7);
  EXPECT_GT(P_gg(0, 0) + P_gg(1, 1), 0.5 * S.trace());
  EXPECT_LT(P(kIdxGrav + 2, kIdxGrav + 2), 1e-7);  // |g| is known
  // Every joint draw leaves the still measurement f = R^T(-g_w) + b_a unchanged across f:
  // df = db_a - R^T dg, whose part perpendicular to f must have no variance.
  Eigen::Matrix<double, 3, 6> D;
  D << Eigen::Matrix3d::Identity(), -R.transpose();
  Eigen::Matrix<double, 6, 6> C;
  C << S, P.block<3, 3>(kIdxBa, kIdxGrav), P.block<3, 3>(kIdxGrav, kIdxBa), P.block<3, 3>(kIdxGrav, kIdxGrav);
  const Eigen::Vector3d fh = R.transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d perp = Eigen::Matrix3d::Identity() - fh * fh.transpose();
  EXPECT_LT((perp * D * C * D.transpose() * perp).norm(), 1e-4 * S.norm());  // the 1e-8 floors
  // Against that, an uncorrelated prior of the same sizes would change f by the full S.
  Eigen::Matrix<double, 6, 6> C0 = C;
  C0.block<3, 3>(0, 3).setZero();
  C0.block<3, 3>(3, 0).setZero();
  EXPECT_GT((perp * D * C0 * D.transpose() * perp).norm(), 0.5 * S.norm());
}

// gravity_release_turn_deg: the bias/gravity split enters P once the heading has turned. The
// body turns in place about the world vertical, so its specific force stays that of the still.
TEST(LinsInit, GravityTiltSplitWaitsForATurn) {
  LinsConfig cfg;
  cfg.init.tilt_uncertainty_in = "gravity";
  cfg.init.gravity_release_turn_deg = 45;
  cfg.failure.max_bad_scans = 1000;  // the sweeps are empty: IMU only
  const StillStart s = Tilted();
  const double w = 0.5;  // [rad/s] about the world vertical, from t = 1.7 s
  const Eigen::Vector3d f = s.R_w_b.transpose() * Eigen::Vector3d(0, 0, cfg.gravity_mps2) + s.b_a;
  const Eigen::Vector3d gyro_turn = s.R_w_b.transpose() * Eigen::Vector3d(0, 0, w);
  LinsOdometry lins(cfg);
  for (int k = 0; k <= 1100; ++k) {
    const double t = 0.005 * k;
    lins.AddImu({t, f, t < 1.7 ? Eigen::Vector3d::Zero() : gyro_turn});
  }
  auto P_gg_h = [&]() { return lins.covariance()(kIdxGrav, kIdxGrav) + lins.covariance()(kIdxGrav + 1, kIdxGrav + 1); };
  double turned_deg = 0, before = -1, after = -1;
  for (int i = 0; i < 40; ++i) {
    RawScan scan;
    scan.t0 = 1.5 + 0.1 * i;
    scan.duration_s = 0.1;
    lins.ProcessScan(scan);
    turned_deg = std::max(0.0, scan.t0 + 0.1 - 1.7) * w * 180 / M_PI;
    if (i == 0) {
      const Eigen::Vector3d fh = f.normalized();
      const Eigen::Matrix3d P_ba = lins.covariance().block<3, 3>(kIdxBa, kIdxBa);
      EXPECT_LT((P_ba - fh * fh.transpose() * P_ba * fh * fh.transpose()).norm(), 1e-6);  // across f: known
      EXPECT_GT(fh.dot(P_ba * fh), 1e-3);                                                   // along f: the prior
    }
    if (turned_deg < 40) before = P_gg_h();
    if (turned_deg > 50 && after < 0) after = P_gg_h();
  }
  const double S = 4e-3;  // the bias prior per axis (lins_odometry.cpp)
  EXPECT_LT(before, 1e-6) << "the split entered before the turn";
  EXPECT_GT(after, 0.5 * 2 * S) << "the split did not enter after " << turned_deg << " deg";
}

TEST(LinsInit, AttitudePriorKeepsGravityFixed) {
  LinsConfig cfg;
  cfg.init.tilt_uncertainty_in = "attitude";
  const StateCov P = Initialized(cfg, Tilted()).P;
  const Eigen::Matrix3d P_gg = P.block<3, 3>(kIdxGrav, kIdxGrav);
  const Eigen::Matrix3d P_rr = P.block<3, 3>(kIdxRot, kIdxRot);
  EXPECT_LT(P_gg.norm(), 1e-7);
  EXPECT_GT(P_rr.trace(), 1e-5);  // roll/pitch carry the bias
}

TEST(LinsInit, UnknownTiltUncertaintyIsAConfigError) {
  LinsConfig cfg;
  cfg.init.tilt_uncertainty_in = "gravitation";
  const std::string e = cfg.Validate();
  EXPECT_NE(e.find("init.tilt_uncertainty_in"), std::string::npos) << e;
  EXPECT_NE(e.find("gravitation"), std::string::npos) << e;
}

}  // namespace
}  // namespace vins::lins
