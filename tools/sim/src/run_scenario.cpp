#include "vins/sim/run_scenario.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <optional>
#include <nlohmann/json.hpp>

#include "vins/common/atomic_file.hpp"
#include "vins/common/errors.hpp"
#include "vins/common/log.hpp"
#include "vins/data/recording_io.hpp"

namespace vins::sim {

std::string ScenarioSummary::ToJson() const {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["seed"] = seed;
  nlohmann::json list = nlohmann::json::array();
  std::array<double, kNumGaits> gait_total{};
  for (const auto& s : sessions) {
    nlohmann::json e;
    e["name"] = s.name;
    e["file"] = s.file;
    if (!s.calibration_file.empty()) e["calibration_file"] = s.calibration_file;
    e["duration_s"] = s.duration_s;
    e["distance_m"] = s.distance_m;
    e["torso_samples"] = s.torso_samples;
    e["foot_samples"] = s.foot_samples;
    e["gait_switches"] = s.gait_switches;
    for (int g = 0; g < kNumGaits; ++g) {
      e["gait_s"][GaitNames()[g]] = s.gait_s[g];
      gait_total[g] += s.gait_s[g];
    }
    e["wall_s"] = s.wall_s;
    list.push_back(e);
  }
  j["sessions"] = list;
  j["session_count"] = sessions.size();
  j["total_duration_s"] = total_duration_s;
  j["total_hours"] = total_duration_s / 3600.0;
  for (int g = 0; g < kNumGaits; ++g) j["gait_s"][GaitNames()[g]] = gait_total[g];
  j["wall_s"] = total_wall_s;
  j["simulate_wall_s"] = simulate_wall_s;
  j["realtime_factor"] = realtime_factor();
  j["realtime_factor_simulate_only"] = total_duration_s / std::max(simulate_wall_s, 1e-9);
  j["cpu_s"] = total_cpu_s;
  j["realtime_factor_cpu"] = total_duration_s / std::max(total_cpu_s, 1e-9);
  return j.dump(2) + "\n";
}

ScenarioSummary RunScenario(const Scenario& scenario, const std::string& out_dir, const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  for (const auto& name : options.only) {
    const bool known = std::any_of(scenario.sessions.begin(), scenario.sessions.end(),
                                   [&](const SessionSpec& s) { return s.name == name; });
    if (!known) throw InputError(scenario.file, "sessions", "no session named '" + name + "'");
  }
  if (options.write_files) EnsureDirectory(out_dir);
  ScenarioSummary sum;
  sum.scenario = scenario.file;
  sum.seed = scenario.seed;
  const auto t_all = Clock::now();
  const std::clock_t cpu_all = std::clock();
  for (const SessionSpec& ss : scenario.sessions) {
    if (!options.only.empty() && std::find(options.only.begin(), options.only.end(), ss.name) == options.only.end())
      continue;
    const auto t0 = Clock::now();
    SessionImuUnits units;
    const Recording rec = SimulateSession(scenario.config, ss, &units);
    std::optional<Recording> calibration;
    if (scenario.imu_calibration)
      calibration = SimulateImuCalibration(scenario.config, *scenario.imu_calibration, units,
                                           ss.seed ^ 0xCA1ULL, ss.name + "_imu_calibration");
    const auto t1 = Clock::now();
    SessionSummary s;
    s.name = ss.name;
    if (options.write_files) {
      s.file = out_dir + "/" + ss.name + ".h5";
      WriteRecordingH5(rec, s.file);
      if (calibration) {
        s.calibration_file = out_dir + "/" + calibration->name + ".h5";
        WriteRecordingH5(*calibration, s.calibration_file);
      }
    }
    const RecordingTruth& tr = *rec.truth;
    s.duration_s = tr.tau[tr.tau.size() - 1];
    const Eigen::Index k = tr.p_w_torso.rows();
    for (Eigen::Index i = 1; i < k; ++i) s.distance_m += (tr.p_w_torso.row(i) - tr.p_w_torso.row(i - 1)).head<2>().norm();
    const double dtau = 1.0 / scenario.config.truth_rate_hz;
    for (int g : tr.gait) s.gait_s[g] += dtau;
    s.gait_switches = static_cast<int>(rec.gait_events.size()) - 1;
    s.torso_samples = static_cast<long>(rec.torso.size());
    s.foot_samples = static_cast<long>(rec.foot.size());
    s.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    sum.simulate_wall_s += std::chrono::duration<double>(t1 - t0).count();
    sum.total_duration_s += s.duration_s;
    log::Info("vins_simulate: " + ss.name + ": " + std::to_string(s.duration_s) + " s, " +
              std::to_string(s.distance_m) + " m, " + std::to_string(s.wall_s) + " s wall");
    sum.sessions.push_back(s);
  }
  sum.total_wall_s = std::chrono::duration<double>(Clock::now() - t_all).count();
  sum.total_cpu_s = static_cast<double>(std::clock() - cpu_all) / CLOCKS_PER_SEC;
  return sum;
}

}  // namespace vins::sim
