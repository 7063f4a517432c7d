#pragma once
// Runs a whole scenario: one recording file per session (DIR/<session>.h5), written atomically,
// and a summary (per session and in total) with the measured speed.
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "vins/sim/scenario.hpp"

namespace vins::sim {

struct SessionSummary {
  std::string name;
  std::string file;
  std::string calibration_file;  ///< the IMU calibration recording (scenario `imu_calibration`)
  double duration_s = 0;     ///< [s] true duration
  double distance_m = 0;     ///< [m] travelled along the path
  long torso_samples = 0, foot_samples = 0;
  std::array<double, kNumGaits> gait_s{};  ///< [s] time per controller gait
  int gait_switches = 0;     ///< switches after the first gait
  double wall_s = 0;         ///< [s] simulation + writing
};

struct ScenarioSummary {
  std::string scenario;
  std::uint64_t seed = 0;
  std::vector<SessionSummary> sessions;
  double total_duration_s = 0;
  double total_wall_s = 0;
  double simulate_wall_s = 0;  ///< [s] without file writing
  double total_cpu_s = 0;      ///< [s] process CPU time (one thread): robust on a loaded machine
  double realtime_factor() const { return total_duration_s / std::max(total_wall_s, 1e-9); }
  /// JSON text (keys: scenario, seed, sessions[...], total_duration_s, total_hours, gait_s,
  /// wall_s, simulate_wall_s, realtime_factor, realtime_factor_simulate_only, cpu_s,
  /// realtime_factor_cpu).
  std::string ToJson() const;
};

struct RunOptions {
  std::vector<std::string> only;  ///< session names to run (empty: all)
  bool write_files = true;
};

ScenarioSummary RunScenario(const Scenario& scenario, const std::string& out_dir,
                            const RunOptions& options = {});

}  // namespace vins::sim
