// The injection point for issue 7: an external velocity measurement along the degenerate
// direction only, through LinsOdometry::SetExternalConstraint, must remove the corridor drift
// that LINS alone has, and leave the other directions to the LiDAR.
#include <gtest/gtest.h>

#include "lins_run_helper.hpp"

namespace vins::lins {
namespace {

/// True torso velocity (from the simulator's trajectory) projected on the degenerate direction.
class TrueVelocityAlongDegenerate : public ExternalConstraint {
 public:
  TrueVelocityAlongDegenerate(const lidar_sim::ScenarioConfig& sc)
      : traj_(sim::BuildSessionTrajectory(sc.sim, {sc.name, sc.route, sc.seed})) {}
  void SetClock(const ClockMap& c) { clock_ = c; }
  bool Linearize(const NavState& x, const DegeneracyResult& d, LinearizedMeasurement& m) override {
    if (!d.degenerate) return false;
    const double tau = (x.t - clock_.offset_s) / (1 + clock_.drift_ppm * 1e-6);
    const Eigen::Vector3d v_true = traj_.Torso(tau).v_w;
    m.H = Eigen::MatrixXd::Zero(1, kStateDim);
    m.H.block<1, 3>(0, kIdxVel) = d.dir_w.transpose();
    m.r = Eigen::VectorXd::Constant(1, d.dir_w.dot(x.v_w - v_true));
    m.R = Eigen::MatrixXd::Constant(1, 1, 0.02 * 0.02);
    return true;
  }

 private:
  sim::Trajectory traj_;
  ClockMap clock_;
};

TEST(LinsExternal, VelocityAlongTheDegenerateDirectionFixesTheCorridor) {
  const LinsConfig cfg = LoadLinsConfig(testing::SourceFile("configs/slam.yaml"));
  const std::string scen = testing::SourceFile("configs/sim/corridor_short.yaml");
  const testing::Run run = testing::SimulateAndRun(scen, cfg, [&](const lidar_sim::ScenarioConfig& sc) {
    auto c = std::make_unique<TrueVelocityAlongDegenerate>(sc);
    // The clock of this seed's torso IMU (the same session is simulated inside the helper).
    c->SetClock(lidar_sim::SimulateSequence(sc, [] {
                  lidar_sim::Scene s;
                  s.Add(lidar_sim::MakeQuad({-1, -1, -1}, {2, 0, 0}, {0, 2, 0}));
                  s.Build();
                  return s;
                }()).recording.truth->torso_clock);
    return c;
  });
  ASSERT_NE(run.status, LinsStatus::kFailed) << run.failure;
  const eval::EvalResult r = eval::Evaluate(run.est, run.truth);
  EXPECT_LT(r.relative_error_pct, 5.0);
  EXPECT_LT(r.ate_rmse_unaligned_m, 0.3);
  int used = 0;
  for (const auto& s : run.results) used += s.external_used;
  EXPECT_GT(used, 200);
}

/// An external constraint that is installed but never constrains a scan (VINS switched off).
class NeverConstrains : public ExternalConstraint {
 public:
  bool Linearize(const NavState&, const DegeneracyResult&, LinearizedMeasurement&) override {
    ++calls;
    return false;
  }
  int calls = 0;
};

TEST(LinsExternal, AnExternalConstraintThatGivesNoRowsLeavesLinsAsAlone) {
  // The fusion modes hand the weak directions to VINS (external_ratio, _max_information).
  // While VINS gives no rows, LINS must run exactly as alone (seed 000 §2): the LiDAR keeps
  // those directions. Before the fix they were dropped whenever the constraint was installed,
  // and the IMU alone held them (seed-3 campus lins+vins: apart from LINS alone from 47.6 s, with
  // VINS off, 0.45 m by 300 s).
  LinsConfig cfg = LoadLinsConfig(testing::SourceFile("configs/slam.yaml"));
  cfg.degeneracy.remap = true;
  cfg.degeneracy.external_ratio = 0.15;  // as configs/slam.yaml's fusion.constraint
  cfg.degeneracy.external_max_information = 83;
  const std::string scen = testing::SourceFile("configs/sim/corridor_short.yaml");
  const testing::Run alone = testing::SimulateAndRun(scen, cfg);
  NeverConstrains* ext = nullptr;
  const testing::Run with = testing::SimulateAndRun(scen, cfg, [&](const lidar_sim::ScenarioConfig&) {
    auto c = std::make_unique<NeverConstrains>();
    ext = c.get();
    return c;
  });
  ASSERT_NE(alone.status, LinsStatus::kFailed) << alone.failure;
  ASSERT_EQ(alone.results.size(), with.results.size());
  ASSERT_NE(ext, nullptr);
  EXPECT_GT(ext->calls, 100);
  int degenerate = 0;
  double max_diff_m = 0;
  for (std::size_t i = 0; i < alone.results.size(); ++i) {
    degenerate += alone.results[i].degeneracy.degenerate;
    max_diff_m = std::max(max_diff_m, (alone.results[i].state.p_w - with.results[i].state.p_w).norm());
  }
  EXPECT_GT(degenerate, 50) << "the corridor must exercise the external directions";
  EXPECT_EQ(max_diff_m, 0.0);
}

}  // namespace
}  // namespace vins::lins
