// vins_simulate: simulated quadruped recordings (torso + foot IMU on their own clocks, gait
// events, ground truth), one HDF5 recording per session of a scenario (README "Simulator").
#include <optional>
#include <string>
#include <vector>

#include "vins/common/atomic_file.hpp"
#include "vins/common/cli.hpp"
#include "vins/common/cli_parse.hpp"
#include "vins/common/errors.hpp"
#include "vins/common/yaml_reader.hpp"
#include "vins/lidar_sim/scenario.hpp"
#include "vins/sim/run_scenario.hpp"
#include "vins/sim/scenario.hpp"

namespace {

struct Args {
  std::string scenario, out, metrics, profile;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> only;
};

// IMU-only scenarios (no top-level `scene` key).
int RunImuScenario(const Args& a) {
  const vins::sim::Scenario sc = vins::sim::LoadScenario(a.scenario, a.seed, a.profile);
  vins::sim::RunOptions opt;
  opt.only = a.only;
  const vins::sim::ScenarioSummary sum = vins::sim::RunScenario(sc, a.out, opt);
  if (!a.metrics.empty()) vins::WriteTextFileAtomic(a.metrics, sum.ToJson());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vins::RunMain("vins_simulate", [&]() -> int {
    CLI::App app{"Simulate quadruped IMU recordings (one DIR/<session>.h5 per session of a scenario)"};
    Args a;
    app.add_option("--scenario", a.scenario, "scenario YAML (configs/sim/*.yaml)")->required();
    app.add_option("--out", a.out, "output directory")->required();
    app.add_option("--seed", a.seed, "seed (replaces the scenario's seed)");
    app.add_option("--only", a.only, "simulate only these sessions (names)");
    app.add_option("--profile", a.profile, "robot profile YAML in place of the scenario's own `profile:` "
                                           "(e.g. configs/sim/profiles/go1.yaml); the scenario's keys still apply over it");
    app.add_option("--metrics", a.metrics, "write a JSON summary (sessions, hours, speed)");
    VINS_PARSE_CLI(app, argc, argv);
    vins::YamlMap root = vins::YamlMap::LoadFile(a.scenario);
    if (root.Has("scene")) {  // LiDAR scenes: dispatched to the LiDAR simulator (issue 6)
      const auto res = vins::lidar_sim::RunSequenceScenario(a.scenario, a.out, a.seed, a.profile);
      if (!a.metrics.empty()) vins::WriteTextFileAtomic(a.metrics, vins::lidar_sim::ToJson(res));
      return 0;
    }
    return RunImuScenario(a);
  });
}
