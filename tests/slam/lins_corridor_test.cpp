// LINS in a smooth corridor whose ends are out of range: the degeneracy analysis (seed 000
// eq. 1-2, and Zhang's criterion) flags the scans and finds the corridor axis.
#include <gtest/gtest.h>

#include <cmath>

#include "lins_run_helper.hpp"

namespace vins::lins {
namespace {

TEST(LinsCorridor, DegenerateAlongTheAxis) {
  const LinsConfig cfg = LoadLinsConfig(testing::SourceFile("configs/slam.yaml"));
  const testing::Run run = testing::SimulateAndRun(testing::SourceFile("configs/sim/corridor_short.yaml"), cfg);
  ASSERT_NE(run.status, LinsStatus::kFailed) << run.failure;
  int n = 0, flagged = 0, zhang = 0, aligned = 0;
  for (const auto& s : run.results) {
    if (!s.updated || s.planar_matches == 0) continue;
    ++n;
    flagged += s.degeneracy.degenerate;
    zhang += s.degeneracy.degenerate_zhang;
    // The corridor runs along world x; the estimate's heading is the truth's within a degree.
    const double ang = std::acos(std::min(1.0, std::abs(s.degeneracy.dir_w.x()))) * 180.0 / M_PI;
    aligned += ang < 10.0;
  }
  ASSERT_GT(n, 200);
  EXPECT_GE(flagged, 0.9 * n);
  EXPECT_GE(zhang, 0.9 * n);
  EXPECT_GE(aligned, 0.9 * n);
}

TEST(LinsCorridor, EachScanReportsTheDirectionsItDroppedTheLidarAlong) {
  // remapped_w projects onto the directions the update dropped the LiDAR along (the loop
  // closure's `degenerate_noise: remapped` loosens the odometry edge there): the corridor axis
  // on the scans whose weakest eigenvalue is below remap_ratio * lambda_max, nothing on the
  // others, and nothing at all with remapping off.
  LinsConfig cfg = LoadLinsConfig(testing::SourceFile("configs/slam.yaml"));
  cfg.degeneracy.remap = true;
  const std::string scenario = testing::SourceFile("configs/sim/corridor_short.yaml");
  const testing::Run on = testing::SimulateAndRun(scenario, cfg);
  ASSERT_NE(on.status, LinsStatus::kFailed) << on.failure;
  int remapped = 0, kept = 0;
  for (const auto& s : on.results) {
    if (!s.updated) continue;
    const auto& e = s.degeneracy.eig_F;
    if (s.degeneracy.degenerate && e(0) < cfg.degeneracy.remap_ratio * e(2) && e(1) >= cfg.degeneracy.remap_ratio * e(2)) {
      ++remapped;
      EXPECT_NEAR(s.remapped_w.trace(), 1.0, 1e-9);                     // one direction ...
      EXPECT_NEAR((s.remapped_w * s.remapped_w - s.remapped_w).norm(), 0.0, 1e-9);  // ... a projector ...
      EXPECT_GT(s.remapped_w(0, 0), 0.97);                              // ... onto the axis
    } else if (e(0) >= cfg.degeneracy.remap_ratio * e(2)) {
      ++kept;
      EXPECT_TRUE(s.remapped_w.isZero());
    }
  }
  EXPECT_GT(remapped, 100);
  cfg.degeneracy.remap = false;
  const testing::Run off = testing::SimulateAndRun(scenario, cfg);
  for (const auto& s : off.results) EXPECT_TRUE(s.remapped_w.isZero());
  RecordProperty("scans_remapped", remapped);
  RecordProperty("scans_kept", kept);
}

TEST(LinsCorridor, AnImuOnlyScanDroppedTheLidarAlongEveryDirection) {
  // A scan with too few correspondences is IMU-only: its remapped_w is the identity, so the
  // loop closure's odometry edge counts it as unheld in every direction.
  LinsConfig cfg = LoadLinsConfig(testing::SourceFile("configs/slam.yaml"));
  constexpr std::size_t kFirst = 40, kLast = 44;  // these scans keep 10 points
  const testing::Run run = testing::SimulateAndRun(
      testing::SourceFile("configs/sim/corridor_short.yaml"), cfg, {}, [&](std::size_t n, RawScan& s) {
        if (n < kFirst || n > kLast) return;
        s.xyz_l.resize(10);
        s.dt.resize(10);
        s.ring.resize(10);
      });
  ASSERT_NE(run.status, LinsStatus::kFailed) << run.failure;
  ASSERT_GT(run.results.size(), kLast + 1);
  for (std::size_t n = kFirst; n <= kLast; ++n) {
    EXPECT_FALSE(run.results[n].updated) << "scan " << n;
    EXPECT_TRUE(run.results[n].remapped_w.isIdentity()) << "scan " << n;
  }
  EXPECT_TRUE(run.results[kLast + 1].updated);  // and the LiDAR takes over again
  EXPECT_FALSE(run.results[kLast + 1].remapped_w.isIdentity());
}

/// |est - true| of the distance travelled along the corridor axis (world x), `after_s` after
/// the first estimated pose.
double AxisLag(const testing::Run& run, double after_s) {
  const double t0 = run.est.front().t;
  const eval::StampedPose* last = &run.est.front();
  for (const auto& p : run.est)
    if (p.t <= t0 + after_s) last = &p;
  const double est = last->p_w.x() - run.est.front().p_w.x();
  const double truth = eval::Interpolate(run.truth, last->t).p_w.x() - eval::Interpolate(run.truth, t0).p_w.x();
  return std::abs(est - truth);
}

TEST(LinsCorridor, RemappingTheUpdateKeepsTheLidarFromHoldingBackTheAxis) {
  // Along the remapped axis the LiDAR has no information, yet through the prior's correlations
  // its rotation and cross-axis rows still move position and velocity there (the walk start
  // lags the IMU's own dead reckoning). remap_update keeps the prior's p, v along the axis.
  LinsConfig cfg = LoadLinsConfig(testing::SourceFile("configs/slam.yaml"));
  cfg.degeneracy.remap = true;
  cfg.degeneracy.remap_ratio = 0.15;  // as in the fusion modes
  cfg.degeneracy.remap_update = false;
  // The independent tilt / acc-bias prior, where the hold-back is largest. With the shipped
  // correlated prior it is smaller to begin with (measured: info only 0.42 m, remap_update 0.32 m).
  cfg.init.correlate_tilt_with_acc_bias = false;
  const std::string scenario = testing::SourceFile("configs/sim/corridor_short.yaml");
  const testing::Run info_only = testing::SimulateAndRun(scenario, cfg);
  cfg.degeneracy.remap_update = true;
  const testing::Run remapped = testing::SimulateAndRun(scenario, cfg);
  ASSERT_NE(info_only.status, LinsStatus::kFailed) << info_only.failure;
  ASSERT_NE(remapped.status, LinsStatus::kFailed) << remapped.failure;
  const double lag_info = AxisLag(info_only, 8.0), lag_remap = AxisLag(remapped, 8.0);
  RecordProperty("lag_info_only_m", std::to_string(lag_info));
  RecordProperty("lag_remap_update_m", std::to_string(lag_remap));
  EXPECT_LT(lag_remap, 0.5 * lag_info) << "info only " << lag_info << " m, remap_update " << lag_remap << " m";
}

}  // namespace
}  // namespace vins::lins
