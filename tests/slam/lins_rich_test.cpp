// LINS on a short simulated feature-rich sequence: accurate, tracking, not degenerate.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "lins_run_helper.hpp"

namespace vins::lins {
namespace {

TEST(LinsRich, TracksTheTruthAndIsNotDegenerate) {
  const LinsConfig cfg = LoadLinsConfig(testing::SourceFile("configs/slam.yaml"));
  const testing::Run run = testing::SimulateAndRun(testing::SourceFile("configs/sim/rich_short.yaml"), cfg);
  ASSERT_EQ(run.status, LinsStatus::kTracking) << run.failure;
  ASSERT_GT(run.est.size(), 250u);
  const eval::EvalResult r = eval::Evaluate(run.est, run.truth);
  EXPECT_GT(r.distance_m, 15.0);
  EXPECT_LT(r.ate_rmse_m, 0.05);
  EXPECT_LT(r.ate_rmse_unaligned_m, 0.15);
  EXPECT_LT(r.kitti_trans_error_pct, 1.0);
  int degenerate = 0, updated = 0;
  for (const auto& s : run.results) {
    degenerate += s.degeneracy.degenerate;
    updated += s.updated;
    EXPECT_LE(s.iterations, cfg.ieskf.max_iterations);
  }
  EXPECT_LE(degenerate, static_cast<int>(0.02 * run.results.size()));
  EXPECT_GT(updated, static_cast<int>(0.95 * run.results.size()));
}

TEST(LinsRich, LoopIsClosedAndTheMapRebuilt) {
  // rich_short's scene walked as a closed 50 m loop and a bit more, so the start is revisited
  // after ~55 s: LINS with loop closure must close it, and the loop-closed trajectory must be
  // better than the online one.
  std::ifstream in(testing::SourceFile("configs/sim/rich_short.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::size_t r = text.find("route:");
  ASSERT_NE(r, std::string::npos);
  text = text.substr(0, r) +
         "route:\n  waypoints: [[-5, 0], [12, 0], [12, 8], [-5, 8], [-5, 0], [2, 0]]\n"
         "  still_start_s: 3.0\n  still_end_s: 1.0\n  schedule:\n    - {gait: walk, length_m: 57, speed_mps: 1.0}\n";
  const std::string path = (std::filesystem::temp_directory_path() / ("rich_loop_" + std::to_string(::getpid()) + ".yaml")).string();
  std::ofstream(path) << text;
  LinsConfig cfg = LoadLinsConfig(testing::SourceFile("configs/slam.yaml"));
  ASSERT_TRUE(cfg.loop_closure.enabled);  // the shipped config closes loops
  cfg.loop_closure.min_age_s = 30;
  const testing::Run run = testing::SimulateAndRun(path, cfg);
  std::remove(path.c_str());
  const LinsOdometry& lins = *run.lins;
  ASSERT_EQ(run.status, LinsStatus::kTracking) << run.failure;
  ASSERT_NE(lins.loop_closure(), nullptr);
  EXPECT_GE(lins.loop_closure()->closures(), 1);
  int closed_scans = 0;
  for (const auto& res : run.results) closed_scans += res.loop_closed;
  EXPECT_EQ(closed_scans, lins.loop_closure()->closures());
  // The loop-closed trajectory against the online one (run.est), same anchor.
  eval::Trajectory closed;
  for (const auto& res : run.results) {
    if (!res.has_pose) continue;
    const Eigen::Isometry3d fin = run.T_truth_est * lins.FinalPose(res.t, res.state.T_w_b());
    closed.push_back({res.t, fin.translation(), Eigen::Quaterniond(fin.linear())});
  }
  const eval::Trajectory& online = run.est;
  const eval::Trajectory& truth = run.truth;
  const double ate_online = eval::Evaluate(online, truth).ate_rmse_unaligned_m;
  const double ate_closed = eval::Evaluate(closed, truth).ate_rmse_unaligned_m;
  RecordProperty("ate_online_m", std::to_string(ate_online));
  RecordProperty("ate_closed_m", std::to_string(ate_closed));
  EXPECT_LT(ate_closed, 0.15);
  EXPECT_LT(ate_closed, 0.9 * ate_online);  // measured 5.8 cm against 8.7 cm online
  // The newest pose is already corrected; the map is rebuilt from the keyframes.
  const auto& last = run.results.back();
  EXPECT_LT((lins.FinalPose(last.t, last.state.T_w_b()).matrix() - last.state.T_w_b().matrix()).norm(), 1e-9);
  EXPECT_GT(lins.GlobalMap().size(), 0.5 * lins.global_map_size());
}

TEST(LinsRich, NoStillStartIsAClearFailure) {
  LinsConfig cfg = LoadLinsConfig(testing::SourceFile("configs/slam.yaml"));
  cfg.init.max_gyro_std = 1e-9;  // nothing counts as still
  lidar_sim::Scene scene;
  std::string text;
  lidar_sim::ScenarioConfig sc = lidar_sim::LoadScenario(testing::SourceFile("configs/sim/rich_short.yaml"), scene, text);
  sc.route.schedule[0].length_m = 2.0;
  sc.route.still_start_s = 1.5;
  const lidar_sim::Sequence seq = lidar_sim::SimulateSequence(sc, scene);
  LinsOdometry lins(cfg);
  const ImuStream& imu = seq.recording.torso;
  for (Eigen::Index k = 0; k < imu.size(); ++k)
    lins.AddImu({imu.t[k], imu.acc.row(k).transpose(), imu.gyro.row(k).transpose()});
  for (const auto& s : seq.scans) {
    RawScan raw;
    raw.t0 = s.t0;
    for (Eigen::Index i = 0; i < s.xyz.rows(); ++i) raw.xyz_l.push_back(s.xyz.row(i).transpose());
    raw.dt = s.dt;
    raw.ring = s.ring;
    const ScanResult r = lins.ProcessScan(raw);
    EXPECT_FALSE(r.has_pose);
    if (lins.status() == LinsStatus::kFailed) break;
  }
  EXPECT_EQ(lins.status(), LinsStatus::kFailed);
  EXPECT_NE(lins.failure_reason().find("no still start"), std::string::npos) << lins.failure_reason();
}

}  // namespace
}  // namespace vins::lins
