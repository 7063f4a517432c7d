#pragma once
// Whole LiDAR scenario runs: scene + route + LiDAR + IMUs -> sequence file. The quadruped's
// motion, IMUs and clocks are engineer "sim"'s model (vins::sim::SimulateSession and the same
// Trajectory); this adds the scene and the LiDAR on the torso.
// Scenario YAML (README "LiDAR simulation and sequences"): top-level keys `name`, `seed`,
// `scene`, `route` (vins::sim::ParseRoute), `lidar`, and optionally the simulator's `robot`,
// `motion`, `gaits`, `imu`, `grid_rate_hz`, `truth_rate_hz` (vins::sim::ParseSimConfig).
#include <cstdint>
#include <optional>
#include <string>

#include "vins/lidar_sim/lidar.hpp"
#include "vins/lidar_sim/scene.hpp"
#include "vins/lidar_sim/sequence.hpp"
#include "vins/sim/simulator.hpp"

namespace vins::lidar_sim {

struct ScenarioConfig {
  std::string name = "scenario";
  std::uint64_t seed = 1;
  sim::SimConfig sim;   ///< robot, motion options, gaits, IMU datasheets, clocks
  sim::Route route;
  LidarConfig lidar;
  std::string profile_override;  ///< vins_simulate --profile, for the provenance text
  std::vector<Mover> movers;     ///< people and vehicles (`movers`), not in the true surfaces
};

/// Parses a scenario file (strict keys); the scene is returned separately.
ScenarioConfig LoadScenario(const std::string& path, Scene& scene, std::string& yaml_text,
                            const std::string& profile_override = "");

/// Simulates the whole run (deterministic for cfg.seed).
Sequence SimulateSequence(const ScenarioConfig& cfg, const Scene& scene);

struct ScenarioRunResult {
  std::string sequence_path;
  std::size_t scans = 0, points = 0;
  double route_length_m = 0, duration_s = 0;
  double sim_seconds = 0;    ///< [s] wall time of the simulation (IMU + LiDAR)
  double lidar_seconds = 0;  ///< [s] wall time of the LiDAR sweeps alone
};

/// {"sequence", "scans", "points", "route_length_m", "duration_s", "sim_seconds",
///  "lidar_seconds", "scans_per_s"}.
std::string ToJson(const ScenarioRunResult& r);

/// `vins_simulate --scenario FILE --out DIR [--seed N]` for scenarios with a `scene` key:
/// writes DIR/sequence.h5. `seed` replaces the file's seed, `profile_override` its profile.
ScenarioRunResult RunSequenceScenario(const std::string& scenario_path, const std::string& out_dir,
                                      std::optional<std::uint64_t> seed,
                                      const std::string& profile_override = "");

}  // namespace vins::lidar_sim
