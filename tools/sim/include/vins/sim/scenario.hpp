#pragma once
// Simulation scenarios from YAML (parsed once, strictly: unknown keys are errors). Schema and
// parameter sources: configs/sim/gait_sessions.yaml; the README section "Simulator".
// A scenario has explicit sessions (`sessions:`, each a route) and/or generated ones
// (`generate:`, random routes and gait plans drawn from the seed).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vins/common/yaml_reader.hpp"
#include "vins/sim/simulator.hpp"

namespace vins::sim {

/// Random sessions: each draws a route (polyline legs and turns) and a gait plan of segments.
struct SessionGenerator {
  int count = 0;
  std::string name_prefix = "session";
  double duration_min_s = 120, duration_max_s = 220;  ///< [s] moving time per session
  double segment_min_s = 20, segment_max_s = 60;      ///< [s] per gait segment
  double leg_min_m = 10, leg_max_m = 40;              ///< [m] polyline legs
  double turn_min_deg = 15, turn_max_deg = 110;       ///< [deg] |turn| at each waypoint
  double still_start_s = 3, still_end_s = 2;          ///< [s]
  /// Plans cycled over the sessions: walk, run, hill (uphill/downhill with walks between),
  /// walk_run, mixed (all four gaits), downhill_first.
  std::vector<std::string> patterns{"walk", "run", "hill", "walk_run", "mixed", "downhill_first"};
  /// After each segment that is not a run, with this probability, the robot trots on the spot
  /// for a time drawn in [pause_min_s, pause_max_s] (same gait and ground); 0: never.
  double pause_probability = 0;
  double pause_min_s = 2, pause_max_s = 5;  ///< [s]
};

struct Scenario {
  std::string file;
  std::uint64_t seed = 1;
  SimConfig config;
  std::vector<SessionSpec> sessions;  ///< explicit sessions, then generated ones
  /// `imu_calibration:` present: each session also gets DIR/<session>_imu_calibration.h5, a
  /// calibration recording of the same two IMU units (SimulateImuCalibration).
  std::optional<ImuCalibrationMotion> imu_calibration;
};

/// Reads robot, motion, gaits, imu, grid_rate_hz, truth_rate_hz from a scenario's root map
/// (the keys it reads are marked used; the caller calls Finish()). Reusable by the LiDAR
/// simulator for its scenarios.
/// `profile: FILE` (relative to the scenario's folder) is read first, as the base that the
/// scenario's own sections then change key by key: one place for a robot's motion and sensors
/// (configs/sim/profiles/). A profile may name a profile of its own.
/// `profile_override` (a path) replaces the scenario's own `profile` (vins_simulate --profile).
SimConfig ParseSimConfig(YamlMap& root, const std::string& profile_override = "");
/// Reads one route (waypoints, ground_z0_m, still_start_s, still_end_s, schedule).
Route ParseRoute(YamlMap& m, const GaitTable& gaits);
/// Expands a generator into sessions (deterministic for the seed).
std::vector<SessionSpec> GenerateSessions(const SessionGenerator& gen, const GaitTable& gaits,
                                          std::uint64_t seed, const std::string& where);

/// Loads a scenario file; `seed_override` replaces the file's `seed`.
Scenario LoadScenario(const std::string& path, std::optional<std::uint64_t> seed_override = {},
                      const std::string& profile_override = "");
Scenario ParseScenario(YamlMap& root, std::optional<std::uint64_t> seed_override = {},
                       const std::string& profile_override = "");

}  // namespace vins::sim
