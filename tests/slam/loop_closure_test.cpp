// Loop closure against synthetic truth: a drifting square loop in a room with pillars must be
// closed and pulled back onto the truth; a corridor revisited must be refused (its along-axis
// position is not observable); poses between keyframes move with the keyframe before them.
#include <gtest/gtest.h>

#include <random>

#include "vins/lins/local_map.hpp"
#include "vins/lins/loop_closure.hpp"

namespace vins::lins {
namespace {

using Cloud = std::vector<Eigen::Vector3d>;

void Rect(Cloud& c, const Eigen::Vector3d& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double step) {
  for (double s = 0; s <= a.norm(); s += step)
    for (double t = 0; t <= b.norm(); t += step) c.push_back(o + s * a.normalized() + t * b.normalized());
}

/// A 40 m room (floor, four walls) with four 1 m pillars; or, with `corridor`, two parallel
/// walls 4 m apart along x and the floor, nothing else.
Cloud World(bool corridor) {
  Cloud c;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  if (corridor) {
    Rect(c, {-60, -2, 0}, 120 * X, 4 * Y, 0.25);
    Rect(c, {-60, -2, 0}, 120 * X, 3 * Z, 0.25);
    Rect(c, {-60, 2, 0}, 120 * X, 3 * Z, 0.25);
    return c;
  }
  Rect(c, {-20, -20, 0}, 40 * X, 40 * Y, 0.3);
  Rect(c, {-20, -20, 0}, 40 * X, 4 * Z, 0.25);
  Rect(c, {-20, 20, 0}, 40 * X, 4 * Z, 0.25);
  Rect(c, {-20, -20, 0}, 40 * Y, 4 * Z, 0.25);
  Rect(c, {20, -20, 0}, 40 * Y, 4 * Z, 0.25);
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(3, 2), Eigen::Vector2d(-5, -3), Eigen::Vector2d(12, -13),
                                  Eigen::Vector2d(-13, 11)}) {
    const Eigen::Vector3d o(q.x(), q.y(), 0);
    Rect(c, o, X, 3 * Z, 0.1);
    Rect(c, o, Y, 3 * Z, 0.1);
    Rect(c, o + Y, X, 3 * Z, 0.1);
    Rect(c, o + X, Y, 3 * Z, 0.1);
  }
  return c;
}

/// What a keyframe at the true pose sees: points within 30 m, body frame, 0.5 m voxels, 1 cm noise.
std::vector<Eigen::Vector3f> Observe(const Cloud& world, const Eigen::Isometry3d& T_w_b, std::mt19937& rng) {
  std::normal_distribution<double> n(0, 0.01);
  Cloud near;
  for (const auto& p : world)
    if ((p - T_w_b.translation()).norm() < 30) near.push_back(T_w_b.inverse() * p);
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : VoxelDownsample(near, 0.5)) out.push_back((p + Eigen::Vector3d(n(rng), n(rng), n(rng))).cast<float>());
  return out;
}

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = RotZ(yaw);
  T.translation() = p + Eigen::Vector3d(0, 0, 0.5);
  return T;
}

/// Keyframes every 0.8 m around a 16 m square, then `extra` more into a second lap.
std::vector<Eigen::Isometry3d> SquareLap(int extra) {
  std::vector<Eigen::Isometry3d> truth;
  const Eigen::Vector3d corners[4] = {{-8, -8, 0}, {8, -8, 0}, {8, 8, 0}, {-8, 8, 0}};
  for (int side = 0; side < 4; ++side)
    for (int s = 0; s < 20; ++s)
      truth.push_back(Pose(corners[side] + RotZ(side * M_PI / 2) * Eigen::Vector3d(0.8 * s, 0, 0), side * M_PI / 2));
  for (int s = 0; s < extra; ++s) truth.push_back(Pose(corners[0] + Eigen::Vector3d(0.8 * s, 0, 0), 0));
  return truth;
}

LoopClosureConfig Enabled() {
  LoopClosureConfig c;
  c.enabled = true;
  return c;
}

TEST(LoopClosure, DriftingSquareLoopIsClosedOntoTheTruth) {
  const Cloud world = World(false);
  std::mt19937 rng(7);
  const std::vector<Eigen::Isometry3d> truth = SquareLap(6);
  // Odometry: every 0.8 m step drifts 0.02 deg in yaw, 3 mm up and 2 mm sideways.
  const Eigen::Isometry3d drift = Pose({0, 0.002, 0.003 - 0.5}, 0.02 * M_PI / 180);
  std::vector<Eigen::Isometry3d> odom{truth[0]};
  LoopClosure lc(Enabled());
  lc.AddKeyframe(0, odom[0], {}, Observe(world, truth[0], rng), {});
  double max_before = 0;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    // The odometry continues from its own (possibly corrected) pose.
    const Eigen::Isometry3d T_odom = odom.back() * (truth[i - 1].inverse() * truth[i]) * drift;
    max_before = std::max(max_before, (T_odom.translation() - truth[i].translation()).norm());
    Eigen::Isometry3d C;
    const bool closed = lc.AddKeyframe(static_cast<double>(i), T_odom, {}, Observe(world, truth[i], rng), {}, &C);
    odom.push_back(closed ? C * T_odom : T_odom);
  }
  ASSERT_GE(lc.closures(), 1);
  const LoopEvent& first = *std::find_if(lc.events().begin(), lc.events().end(), [](const LoopEvent& e) { return e.accepted; });
  EXPECT_LT(first.rms_m, 0.03);
  EXPECT_GT(first.eig_ratio, 0.05);
  EXPECT_GT(max_before, 0.25);  // the drift was real
  // Every keyframe up to the first closure, at its graph pose, against the truth.
  double max_after = 0;
  for (int i = 0; i <= first.keyframe; ++i)
    max_after = std::max(max_after, (lc.keyframes()[static_cast<std::size_t>(i)].T_w_b.translation() -
                                     truth[static_cast<std::size_t>(i)].translation()).norm());
  EXPECT_LT((lc.keyframes()[static_cast<std::size_t>(first.keyframe)].T_w_b.translation() -
             truth[static_cast<std::size_t>(first.keyframe)].translation()).norm(), 0.05);
  EXPECT_LT(max_after, 0.5 * max_before);
  // A pose between two keyframes moves with the keyframe before it.
  const auto& kf = lc.keyframes()[20];
  const Eigen::Isometry3d T_between = kf.T_w_b_added * Pose({0.3, 0, -0.5}, 0.01);
  const Eigen::Isometry3d expect = kf.T_w_b * Pose({0.3, 0, -0.5}, 0.01);
  EXPECT_LT((lc.Correct(kf.t + 0.5, T_between).matrix() - expect.matrix()).norm(), 1e-9);
  EXPECT_LT((lc.Correct(-1.0, T_between).matrix() - T_between.matrix()).norm(), 1e-12);  // before any keyframe
}

/// One lap of the square; the odometry slips 2.5 cm per step along the travel on the second
/// side only. Returns the largest error over the first side's keyframes after the closure, with
/// or without telling the graph that the second side was degenerate along the travel.
double FirstSideErrorAfterSlip(bool flag_degenerate) {
  const Cloud world = World(false);
  std::mt19937 rng(11);
  const std::vector<Eigen::Isometry3d> truth = SquareLap(4);
  LoopClosure lc(Enabled());
  Eigen::Isometry3d odom = truth[0];
  lc.AddKeyframe(0, odom, {}, Observe(world, truth[0], rng), {});
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const bool slipping = i >= 20 && i < 40;
    Eigen::Isometry3d step = truth[i - 1].inverse() * truth[i];
    if (slipping) step.translation().x() += 0.025;  // body x is the travel direction
    const Eigen::Isometry3d T_odom = odom * step;
    const Eigen::Vector3d u = T_odom.linear().col(0);
    const Eigen::Matrix3d cov = slipping && flag_degenerate ? (std::pow(0.05 * 0.8, 2) * u * u.transpose()).eval()
                                                           : Eigen::Matrix3d::Zero().eval();
    Eigen::Isometry3d C;
    const bool closed = lc.AddKeyframe(static_cast<double>(i), T_odom, {}, Observe(world, truth[i], rng), {}, &C, cov);
    odom = closed ? C * T_odom : T_odom;
  }
  EXPECT_GE(lc.closures(), 1);
  double worst = 0;
  for (int i = 0; i < 20; ++i)
    worst = std::max(worst, (lc.keyframes()[static_cast<std::size_t>(i)].T_w_b.translation() -
                             truth[static_cast<std::size_t>(i)].translation()).norm());
  return worst;
}

TEST(LoopClosure, CorrectionGoesWhereTheLidarWasDegenerate) {
  const double spread = FirstSideErrorAfterSlip(false), placed = FirstSideErrorAfterSlip(true);
  EXPECT_GT(spread, 0.08);  // spread evenly, the 0.5 m slip moves the side that never slipped ...
  // ... told where the LiDAR was blind (5 % of the step there against 2 cm/sqrt(m)), the graph
  // puts most of the correction on the slipping side.
  EXPECT_LT(placed, 0.6 * spread);
}

TEST(LoopClosure, CorridorRevisitIsRefusedAsDegenerate) {
  const Cloud world = World(true);
  std::mt19937 rng(3);
  LoopClosure lc(Enabled());
  const Eigen::Isometry3d t0 = Pose({0, 0, 0}, 0), t1 = Pose({0.8, 0, 0}, 0);
  lc.AddKeyframe(0, t0, {}, Observe(world, t0, rng), {});
  Eigen::Isometry3d odom1 = t1;
  odom1.translation().x() += 0.4;  // along the corridor: nothing can tell
  EXPECT_FALSE(lc.AddKeyframe(100, odom1, {}, Observe(world, t1, rng), {}));
  ASSERT_EQ(lc.events().size(), 1u);
  EXPECT_FALSE(lc.events()[0].accepted);
  EXPECT_EQ(lc.events()[0].reason, "degenerate");
  EXPECT_LT(lc.events()[0].eig_ratio, 0.01);
  EXPECT_EQ(lc.closures(), 0);
}

TEST(LoopClosure, SlidingRegistrationIsRefusedByTheProbe) {
  // The same corridor revisit with the eigenvalue check off: only the uniqueness probe is left
  // to notice that the registration slides along the axis.
  const Cloud world = World(true);
  std::mt19937 rng(3);
  LoopClosureConfig cfg = Enabled();
  cfg.min_eig_ratio = 0;
  LoopClosure lc(cfg);
  const Eigen::Isometry3d t0 = Pose({0, 0, 0}, 0), t1 = Pose({0.8, 0, 0}, 0);
  lc.AddKeyframe(0, t0, {}, Observe(world, t0, rng), {});
  Eigen::Isometry3d odom1 = t1;
  odom1.translation().x() += 0.4;
  EXPECT_FALSE(lc.AddKeyframe(100, odom1, {}, Observe(world, t1, rng), {}));
  ASSERT_EQ(lc.events().size(), 1u);
  EXPECT_EQ(lc.events()[0].reason, "not unique");
  EXPECT_GT(lc.events()[0].probe_disagreement_m, cfg.max_probe_disagreement_m);
}

TEST(LoopClosure, MapPointsComeBackFromTheSpillFile) {
  LoopClosure lc(LoopClosureConfig{});
  std::vector<Eigen::Vector3f> a{{1, 2, 3}, {4, 5, 6}}, b{{-1, 0.5f, 7}};
  lc.AddKeyframe(0, Eigen::Isometry3d::Identity(), {}, {}, a);
  lc.AddKeyframe(1, Eigen::Isometry3d::Identity(), {}, {}, {});
  lc.AddKeyframe(2, Eigen::Isometry3d::Identity(), {}, {}, b);
  ASSERT_EQ(lc.MapPoints(0).size(), 2u);
  EXPECT_EQ(lc.MapPoints(0)[1], a[1]);
  EXPECT_TRUE(lc.MapPoints(1).empty());
  ASSERT_EQ(lc.MapPoints(2).size(), 1u);
  EXPECT_EQ(lc.MapPoints(2)[0], b[0]);
  EXPECT_EQ(lc.MapPoints(0)[0], a[0]);  // out of order, after a later write
}

TEST(LoopClosure, DisabledOrTooYoungSearchesNothing) {
  const Cloud world = World(false);
  std::mt19937 rng(5);
  LoopClosureConfig off;
  LoopClosure a(off), b(Enabled());
  const Eigen::Isometry3d T = Pose({0, 0, 0}, 0);
  for (LoopClosure* lc : {&a, &b}) {
    lc->AddKeyframe(0, T, {}, Observe(world, T, rng), {});
    lc->AddKeyframe(off.min_age_s * (lc == &a ? 2 : 0.5), T, {}, Observe(world, T, rng), {});
    EXPECT_TRUE(lc->events().empty());
  }
  LoopClosureConfig bad = Enabled();
  bad.min_inliers = 2;
  EXPECT_NE(bad.Validate().find("loop_closure.min_inliers"), std::string::npos);
  LoopClosureConfig noise = Enabled();
  noise.degenerate_noise = "remapped";
  EXPECT_EQ(noise.Validate(), "");
  noise.degenerate_noise = "weak";
  EXPECT_NE(noise.Validate().find("loop_closure.degenerate_noise"), std::string::npos);
  EXPECT_NE(noise.Validate().find("'weak'"), std::string::npos);
  noise.degenerate_noise = "remapped";
  noise.degenerate_error = "pink";
  EXPECT_NE(noise.Validate().find("loop_closure.degenerate_error"), std::string::npos);
  noise.degenerate_error = "bias";
  noise.degenerate_bias_rel = -0.1;
  EXPECT_NE(noise.Validate().find("loop_closure.degenerate_bias_rel"), std::string::npos);
}

// The odometry edge's extra noise where the LiDAR gave a direction up. White: each step on its
// own, (sigma_rel * step)^2. Bias: a stretch of length L gets (b L)^2 in all, whatever its steps;
// a step the LiDAR held throughout ends the stretch, and a step dropped on half its scans counts
// half its length.
TEST(LoopClosure, DegenerateStepNoiseIsWhitePerStepOrOneBiasPerStretch) {
  const Eigen::Vector3d u = Eigen::Vector3d(1, 1, 0).normalized();
  const Eigen::Matrix3d D = u * u.transpose();
  LoopClosureConfig white;
  double run = 0;
  EXPECT_TRUE(DegenerateStepCovariance(white, D, 0.8, run).isApprox(std::pow(0.3 * 0.8, 2) * D));
  EXPECT_EQ(run, 0.0);

  LoopClosureConfig bias;
  bias.degenerate_error = "bias";
  bias.degenerate_bias_rel = 0.05;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  run = 0;
  for (int k = 0; k < 25; ++k) sum += DegenerateStepCovariance(bias, D, 0.8, run);  // 20 m dropped
  EXPECT_NEAR(run, 20.0, 1e-12);
  EXPECT_TRUE(sum.isApprox(std::pow(0.05 * 20.0, 2) * D, 1e-12)) << sum;
  // Later steps of a stretch are noisier than its first: the bias has had longer to act.
  double r2 = 0;
  const double first = u.dot(DegenerateStepCovariance(bias, D, 0.8, r2) * u);
  EXPECT_GT(u.dot(DegenerateStepCovariance(bias, D, 0.8, run) * u), 10 * first);
  // Held throughout: no extra noise, and the next stretch starts again from nothing.
  EXPECT_TRUE(DegenerateStepCovariance(bias, Eigen::Matrix3d::Zero(), 0.8, run).isZero());
  EXPECT_EQ(run, 0.0);
  EXPECT_NEAR(u.dot(DegenerateStepCovariance(bias, D, 0.8, run) * u), first, 1e-15);
  // Dropped on half the scans: half the step's length, along the same direction.
  run = 0;
  const Eigen::Matrix3d half = DegenerateStepCovariance(bias, 0.5 * D, 0.8, run);
  EXPECT_NEAR(run, 0.4, 1e-12);
  EXPECT_TRUE(half.isApprox(std::pow(0.05 * 0.4, 2) * D, 1e-12)) << half;
}

}  // namespace
}  // namespace vins::lins
