// vins_bench_lins: LINS timing and memory on a long simulated run, streamed (each sweep is cast
// and processed at once, so only LINS' own memory grows). Not a test; writes JSON.
//   vins_bench_lins --scenario configs/sim/campus.yaml --config configs/slam.yaml --minutes 30 --out B.json
// The scenario's route is repeated (closed loops) until the requested walking time.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "vins/common/atomic_file.hpp"
#include "vins/common/cli.hpp"
#include "vins/common/cli_parse.hpp"
#include "vins/common/errors.hpp"
#include "vins/common/log.hpp"
#include "vins/eval/metrics.hpp"
#include "vins/eval/trajectory.hpp"
#include "vins/lidar_sim/scenario.hpp"
#include "vins/lins/lins_config_yaml.hpp"
#include "vins/lins/lins_odometry.hpp"
#include "loop_closure_json.hpp"

namespace {

double RssMb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string k(key);
  while (std::getline(f, line))
    if (line.rfind(k, 0) == 0) return std::stod(line.substr(k.size())) / 1024.0;
  return 0;
}

/// Heap bytes in use [MB] as the allocator sees them (live data, not fragmentation); -1 unknown.
double HeapInUseMb() {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  const struct mallinfo2 mi = mallinfo2();
  return static_cast<double>(mi.uordblks + mi.hblkhd) / (1024.0 * 1024.0);
#else
  return -1;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  return vins::RunMain("vins_bench_lins", [&]() -> int {
    CLI::App app{"LINS per-scan time and memory over a long streamed simulated run (JSON)"};
    std::string scenario, cfg_path, out;
    double minutes = 5;
    int trace_every = 100;
    app.add_option("--scenario", scenario, "LiDAR scenario YAML (its route is looped)")->required();
    app.add_option("--config", cfg_path, "SLAM config (section lins)")->required();
    app.add_option("--minutes", minutes, "walking time to simulate [min]");
    app.add_option("--out", out, "JSON output")->required();
    app.add_option("--trace-every", trace_every, "scans between RSS samples of rss_trace")->check(CLI::PositiveNumber);
    std::string traj_dir;
    app.add_option("--trajectories", traj_dir, "also write trajectory.tum (final), trajectory_online.tum and truth.tum here");
    VINS_PARSE_CLI(app, argc, argv);
    if (!(minutes > 0 && minutes <= 120)) throw vins::InputError("--minutes", std::to_string(minutes), "must be in (0, 120]");
    vins::lidar_sim::Scene scene;
    std::string text;
    vins::lidar_sim::ScenarioConfig sc = vins::lidar_sim::LoadScenario(scenario, scene, text);
    const vins::lins::LinsConfig cfg = vins::lins::LoadLinsConfig(cfg_path);
    // Loop the route: repeat the waypoints, one schedule segment for the whole walk.
    auto& wp = sc.route.waypoints_w;
    const std::vector<Eigen::Vector2d> lap(wp.begin(), wp.end());
    const double speed = sc.route.schedule.front().speed_mps;
    double lap_len = 0;
    for (std::size_t i = 1; i < lap.size(); ++i) lap_len += (lap[i] - lap[i - 1]).norm();
    const double total = speed * minutes * 60.0;
    while (lap_len * (static_cast<double>(wp.size()) / lap.size()) < total + 2 * lap_len)
      wp.insert(wp.end(), lap.begin() + 1, lap.end());
    sc.route.schedule = {{sc.route.schedule.front().gait, total, speed, 0.0}};
    vins::sim::SessionSpec session{sc.name, sc.route, sc.seed};
    const double rss0 = RssMb("VmRSS:");
    const vins::Recording rec = vins::sim::SimulateSession(sc.sim, session);
    const vins::sim::Trajectory traj = vins::sim::BuildSessionTrajectory(sc.sim, session);
#if defined(__GLIBC__)
    // Hand the simulation's freed transient back to the system, so the RSS trace below shows
    // the streamed part's own memory rather than reuse of that pool.
    malloc_trim(0);
#endif
    const double rss_after_imu = RssMb("VmRSS:");
    // The IMU simulation above has its own transient peak; reset the high-water mark (Linux
    // clear_refs "5") so the streamed part's peak, LINS', is measured on its own.
    const double peak_before_stream = RssMb("VmHWM:");
    bool hwm_reset = false;
    {
      std::ofstream cr("/proc/self/clear_refs");
      cr << "5";
      cr.flush();
      hwm_reset = static_cast<bool>(cr) && RssMb("VmHWM:") <= RssMb("VmRSS:") + 1.0;
    }
    vins::log::Info("vins_bench_lins: " + std::to_string(traj.distance()) + " m, " +
                    std::to_string(traj.duration()) + " s simulated IMU; streaming sweeps");
    vins::lins::LinsOdometry lins(cfg);
    const vins::ClockMap clk = rec.truth->torso_clock;
    std::mt19937_64 rng(sc.seed);
    const double sweep = sc.lidar.sweep_s();
    const auto pose = [&](double tau) {
      const vins::sim::Pose p = traj.TorsoPose(tau);
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = p.q_w.normalized().toRotationMatrix();
      T.translation() = p.p_w;
      return T;
    };
    std::vector<double> ms;
    nlohmann::json rss_trace = nlohmann::json::array();
    vins::eval::Trajectory est, truth;
    // The bench's own per-scan records, allocated up front so the heap trace shows LINS' growth.
    const std::size_t expected_scans = static_cast<std::size_t>(traj.duration() / sweep) + 1;
    ms.reserve(expected_scans);
    est.reserve(expected_scans);
    truth.reserve(expected_scans);
    Eigen::Index k = 0;
    double sim_s = 0;
    int degenerate = 0;
    for (long i = 0;; ++i) {
      const double tau0 = i * sweep;
      if (tau0 + sweep > traj.duration()) break;
      const auto t_sim = std::chrono::steady_clock::now();
      const vins::lidar_sim::LidarScan s = vins::lidar_sim::SimulateSweep(scene, sc.lidar, pose, tau0, clk.ToTorso(tau0), rng);
      sim_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_sim).count();
      vins::lins::RawScan raw;
      raw.t0 = s.t0;
      raw.duration_s = sweep;
      raw.rings = sc.lidar.beams;
      raw.xyz_l.resize(s.size());
      for (std::size_t j = 0; j < s.size(); ++j) raw.xyz_l[j] = s.xyz.row(static_cast<Eigen::Index>(j)).transpose();
      raw.dt = s.dt;
      raw.ring = s.ring;
      if (!vins::lins::FeedImuThrough(lins, rec.torso, k, raw.t0 + sweep)) break;  // the IMU ends first
      const vins::lins::ScanResult r = lins.ProcessScan(raw);
      if (lins.status() == vins::lins::LinsStatus::kFailed) break;
      if (i % trace_every == 0)
        rss_trace.push_back({{"t_s", tau0},
                             {"rss_mb", RssMb("VmRSS:")},
                             {"heap_in_use_mb", HeapInUseMb()},
                             {"global_map_points", lins.global_map_size()},
                             {"global_map_resident_mb", lins.global_map().resident_bytes() / (1024.0 * 1024.0)},
                             {"global_map_spill_mb", lins.global_map().spill_bytes() / (1024.0 * 1024.0)},
                             {"local_map_keyframes", lins.local_map().keyframes()},
                             {"local_map_points", lins.local_map().edges().size() + lins.local_map().planars().size()}});
      if (!r.has_pose) continue;
      ms.push_back(r.ms);
      degenerate += r.degeneracy.degenerate;
      vins::eval::StampedPose p;
      p.t = r.t;
      p.p_w = r.state.p_w;
      p.q_w_b = Eigen::Quaterniond(r.state.R_w_b);
      est.push_back(p);
      const vins::sim::Pose g = traj.TorsoPose((r.t - clk.offset_s) / (1.0 + clk.drift_ppm * 1e-6));
      truth.push_back({r.t, g.p_w, g.q_w});
    }
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0;
    for (double x : ms) mean += x;
    mean /= std::max<std::size_t>(1, ms.size());
    nlohmann::json j;
    j["scenario"] = scenario;
    j["minutes"] = minutes;
    j["scans"] = ms.size();
    j["status"] = vins::lins::ToString(lins.status());
    j["failure_reason"] = lins.failure_reason();
    j["scan_ms_mean"] = mean;
    j["scan_ms_p95"] = sorted.empty() ? 0 : sorted[static_cast<std::size_t>(0.95 * (sorted.size() - 1))];
    j["scan_ms_max"] = sorted.empty() ? 0 : sorted.back();
    j["degenerate_fraction"] = ms.empty() ? 0 : static_cast<double>(degenerate) / ms.size();
    j["peak_rss_mb"] = std::max(peak_before_stream, RssMb("VmHWM:"));  // whole process
    j["peak_rss_setup_mb"] = peak_before_stream;                         // scene + IMU simulation
    if (hwm_reset) j["peak_rss_streaming_mb"] = RssMb("VmHWM:");       // while LINS runs
    j["rss_start_mb"] = rss0;
    j["rss_after_imu_sim_mb"] = rss_after_imu;
    j["rss_trace"] = rss_trace;
    // RSS at 25/50/75/100 % of the run (nearest trace sample at or before), for the note.
    nlohmann::json quart = nlohmann::json::object();
    if (!rss_trace.empty()) {
      const double t_last = rss_trace.back()["t_s"].get<double>();
      for (int q : {25, 50, 75, 100}) {
        const double tq = t_last * q / 100.0;
        nlohmann::json best = rss_trace.front();
        for (const auto& e : rss_trace)
          if (e["t_s"].get<double>() <= tq + 1e-9) best = e;
        quart[std::to_string(q)] = {{"t_s", best["t_s"]}, {"rss_mb", best["rss_mb"]}, {"heap_in_use_mb", best["heap_in_use_mb"]}};
      }
    }
    j["rss_at_pct"] = quart;
    j["lidar_sim_scans_per_s"] = ms.size() / std::max(1e-9, sim_s);
    j["global_map_points"] = lins.global_map_size();
    j["rss_end_mb"] = RssMb("VmRSS:");
    if (est.size() > 2) {
      // After loop closures every pose moves with the keyframe before it (as vins_slam's
      // trajectory.tum); the online estimate is kept beside it.
      vins::eval::Trajectory final_est = est;
      for (auto& p : final_est) {
        const Eigen::Isometry3d T = lins.FinalPose(p.t, p.T());
        p.p_w = T.translation();
        p.q_w_b = Eigen::Quaterniond(T.linear());
      }
      if (!traj_dir.empty()) {
        vins::EnsureDirectory(traj_dir);
        vins::eval::WriteTum(traj_dir + "/trajectory.tum", final_est);
        vins::eval::WriteTum(traj_dir + "/trajectory_online.tum", est);
        vins::eval::WriteTum(traj_dir + "/truth.tum", truth);
      }
      const vins::eval::EvalResult e = vins::eval::Evaluate(final_est, truth);
      const vins::eval::EvalResult e_online = vins::eval::Evaluate(est, truth);
      j["distance_m"] = e.distance_m;
      j["ate_rmse_m"] = e.ate_rmse_m;
      j["kitti_trans_error_pct"] = e.kitti_trans_error_pct;
      j["ate_rmse_online_m"] = e_online.ate_rmse_m;
      j["kitti_trans_error_online_pct"] = e_online.kitti_trans_error_pct;
    }
    if (const auto* lc = lins.loop_closure()) j["loop_closure"] = LoopClosureJson(*lc);
    vins::WriteTextFileAtomic(out, j.dump(2) + "\n");
    vins::log::Info("vins_bench_lins: wrote " + out);
    return 0;
  });
}
