#pragma once
// Test helper: simulate a scenario (configs/sim/...) and run LINS over it, in memory.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vins/eval/metrics.hpp"
#include "vins/lidar_sim/scenario.hpp"
#include "vins/lins/lins_config_yaml.hpp"
#include "vins/lins/lins_odometry.hpp"

namespace vins::lins::testing {

struct Run {
  lidar_sim::Sequence seq;
  std::vector<ScanResult> results;
  eval::Trajectory est, truth;  ///< est anchored at the first true pose
  Eigen::Isometry3d T_truth_est = Eigen::Isometry3d::Identity();  ///< that anchor
  LinsStatus status = LinsStatus::kInitializing;
  std::string failure;
  std::unique_ptr<LinsOdometry> lins;  ///< kept for inspection (loop closure, maps)
};

/// `make_external` (optional) builds an external constraint for the run from the scenario;
/// `edit_scan` (optional) changes the n-th scan before LINS sees it.
inline Run SimulateAndRun(
    const std::string& scenario, const LinsConfig& cfg,
    const std::function<std::unique_ptr<ExternalConstraint>(const lidar_sim::ScenarioConfig&)>& make_external = {},
    const std::function<void(std::size_t n, RawScan&)>& edit_scan = {}) {
  Run run;
  lidar_sim::Scene scene;
  std::string text;
  const lidar_sim::ScenarioConfig sc = lidar_sim::LoadScenario(scenario, scene, text);
  run.seq = lidar_sim::SimulateSequence(sc, scene);
  run.lins = std::make_unique<LinsOdometry>(cfg);
  LinsOdometry& lins = *run.lins;
  std::unique_ptr<ExternalConstraint> ext;
  if (make_external) {
    ext = make_external(sc);
    lins.SetExternalConstraint(ext.get());
  }
  const ImuStream& imu = run.seq.recording.torso;
  Eigen::Index k = 0;
  for (const auto& s : run.seq.scans) {
    RawScan raw;
    raw.t0 = s.t0;
    raw.duration_s = run.seq.lidar.sweep_s();
    raw.rings = run.seq.lidar.beams;
    for (Eigen::Index i = 0; i < s.xyz.rows(); ++i) raw.xyz_l.push_back(s.xyz.row(i).transpose());
    raw.dt = s.dt;
    raw.ring = s.ring;
    if (edit_scan) edit_scan(run.results.size(), raw);
    if (!FeedImuThrough(lins, imu, k, raw.t0 + raw.duration_s)) break;  // the IMU ends first
    run.results.push_back(lins.ProcessScan(raw));
    if (lins.status() == LinsStatus::kFailed) break;
  }
  run.status = lins.status();
  run.failure = lins.failure_reason();
  const RecordingTruth& tr = *run.seq.recording.truth;
  for (Eigen::Index i = 0; i < tr.tau.size(); ++i) {
    eval::StampedPose p;
    p.t = tr.torso_clock.ToTorso(tr.tau[i]);
    p.p_w = tr.p_w_torso.row(i).transpose();
    p.q_w_b = Eigen::Quaterniond(tr.q_w_torso(i, 0), tr.q_w_torso(i, 1), tr.q_w_torso(i, 2), tr.q_w_torso(i, 3));
    run.truth.push_back(p);
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  bool anchored = false;
  for (const auto& r : run.results) {
    if (!r.has_pose) continue;
    if (!anchored) {
      const eval::StampedPose g = eval::Interpolate(run.truth, r.t);
      T.linear() = g.q_w_b.toRotationMatrix() * r.state.R_w_b.transpose();
      T.translation() = g.p_w - T.linear() * r.state.p_w;
      anchored = true;
      run.T_truth_est = T;
    }
    eval::StampedPose p;
    p.t = r.t;
    p.p_w = T * r.state.p_w;
    p.q_w_b = Eigen::Quaterniond(T.linear() * r.state.R_w_b);
    run.est.push_back(p);
  }
  return run;
}

inline std::string SourceFile(const std::string& rel) { return std::string(VINS_SOURCE_DIR) + "/" + rel; }

}  // namespace vins::lins::testing
