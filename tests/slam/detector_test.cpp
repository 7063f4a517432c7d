// Zero-velocity detectors: the statistics against their definitions, the sliding minimum
// against brute force, gait switching, and the adaptive threshold across speeds.
#include <gtest/gtest.h>

#include <random>

#include "vins/ins/pyshoe_protocol.hpp"
#include "vins/ins/synthetic_foot.hpp"
#include "vins/ins/zero_velocity_detector.hpp"

namespace vins::ins {
namespace {

ImuStream RandomImu(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  ImuStream imu;
  imu.Resize(n);
  for (int k = 0; k < n; ++k) {
    imu.t[k] = 0.005 * k;
    imu.acc.row(k) << 0.3 * nd(rng), 0.3 * nd(rng), -9.8 + 0.3 * nd(rng);
    imu.gyro.row(k) << 0.1 * nd(rng), 0.1 * nd(rng), 0.1 * nd(rng);
  }
  return imu;
}

TEST(ShoeStatistic, MatchesSkogDefinition) {
  const ImuStream imu = RandomImu(103, 1);
  for (bool block : {false, true}) {
    DetectorParams p;
    p.block_windows = block;
    p.window = 5;
    const Eigen::VectorXd T = ShoeStatistic(imu, p);
    for (Eigen::Index k = 0; k < imu.size(); ++k) {
      Eigen::Index b = block ? (k / 5) * 5 : std::clamp<Eigen::Index>(k - 2, 0, imu.size() - 5);
      if (block && b + 5 > imu.size()) {
        EXPECT_EQ(T[k], 0.0);  // PyShoe's incomplete last block
        continue;
      }
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (Eigen::Index i = b; i < b + 5; ++i) m += imu.acc.row(i).transpose() / 5.0;
      double t = 0;
      for (Eigen::Index i = b; i < b + 5; ++i) {
        t += (imu.acc.row(i).transpose() - p.g_mps2 * m / m.norm()).squaredNorm() /
             (p.sigma_a_mps2 * p.sigma_a_mps2);
        t += imu.gyro.row(i).squaredNorm() / (p.sigma_w_radps * p.sigma_w_radps);
      }
      EXPECT_NEAR(T[k], t / 5.0, 1e-9 * t) << "k " << k << " block " << block;
    }
  }
}

TEST(MeanRateStatistic, IsWindowMeanOfRateNorm) {
  const ImuStream imu = RandomImu(50, 2);
  DetectorParams p;
  p.kind = DetectorKind::kMeanAngularRate;
  p.window = 4;
  const Eigen::VectorXd T = MeanRateStatistic(imu, p);
  const Eigen::Index k = 20;  // window [18, 22)
  double s = 0;
  for (Eigen::Index i = 18; i < 22; ++i) s += imu.gyro.row(i).norm();
  EXPECT_NEAR(T[k], s / 4.0, 1e-12);
}

TEST(SlidingMin, MatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::VectorXd x(300);
  for (int i = 0; i < 300; ++i) x[i] = u(rng);
  for (int L : {1, 2, 7, 50}) {
    const Eigen::VectorXd c = SlidingMin(x, L, true), m = SlidingMin(x, L, false);
    for (int k = 0; k < 300; ++k) {
      EXPECT_EQ(c[k], x.segment(std::max(0, k - L + 1), k - std::max(0, k - L + 1) + 1).minCoeff());
      const int b = std::max(0, k - L + 1 + L / 2), e = std::min(299, k + L / 2);
      EXPECT_EQ(m[k], x.segment(b, e - b + 1).minCoeff()) << "L " << L << " k " << k;
    }
  }
}

TEST(DetectStance, GaitLabelsSwitchParameters) {
  const ImuStream imu = RandomImu(400, 4);
  DetectorConfig c;
  DetectorParams never, always;
  never.threshold = 1e-30;
  always.threshold = 1e300;
  c.per_gait[Gait::kWalk] = never;
  c.per_gait[Gait::kRun] = always;
  std::vector<Gait> g(400, Gait::kWalk);
  for (int k = 200; k < 400; ++k) g[static_cast<size_t>(k)] = Gait::kRun;
  const StanceDetection d = DetectStance(imu, g, c, 200, "test");
  for (int k = 0; k < 400; ++k) EXPECT_EQ(d.stance[static_cast<size_t>(k)], k >= 200 ? 1 : 0);
  EXPECT_EQ(d.threshold[10], 1e-30);
  EXPECT_EQ(d.threshold[300], 1e300);
}

// Mid-swing the foot can move at nearly constant velocity with little rotation (the simulated
// 15 deg uphill walk: ~1.5 m/s); the IMU then reads as if still for one SHOE block. Such a dip
// is no stance: min_stance_s drops runs shorter than a stance can last, and keeps the real ones.
TEST(DetectStance, MinStanceDurationDropsMidSwingDips) {
  SyntheticFootConfig sc;
  sc.strides = 6;
  SyntheticFoot s = MakeSyntheticFoot(sc);
  // A 6-sample "constant velocity" moment in the middle of each swing (after the still start).
  std::vector<Eigen::Index> dips;
  for (Eigen::Index k = 1; k < s.imu.size(); ++k) {
    const auto i = static_cast<size_t>(k);
    if (s.stance[i - 1] && !s.stance[i] && s.imu.t[k] > sc.still_s) {
      Eigen::Index e = k;
      while (e < s.imu.size() && !s.stance[static_cast<size_t>(e)]) ++e;
      dips.push_back((k + e) / 2);
    }
  }
  ASSERT_GE(dips.size(), 4u);
  for (Eigen::Index m : dips)
    for (Eigen::Index k = m - 3; k < m + 3; ++k) {
      s.imu.acc.row(k) = s.imu.acc.row(0);  // gravity only, as at the still start
      s.imu.gyro.row(k).setZero();
    }
  DetectorConfig c;
  DetectorParams p;
  p.sigma_a_mps2 = 0.01;
  p.sigma_w_radps = 0.01;
  p.g_mps2 = s.imu.acc.row(0).norm();
  p.threshold = 1e3;
  c.per_gait[Gait::kWalk] = p;
  const StanceDetection plain = DetectStance(s.imu, {}, c, 200, "synthetic");
  c.per_gait[Gait::kWalk].min_stance_s = 0.05;
  const StanceDetection filtered = DetectStance(s.imu, {}, c, 200, "synthetic");
  int fired = 0;
  for (Eigen::Index m : dips) {
    fired += plain.stance[static_cast<size_t>(m)];
    EXPECT_EQ(filtered.stance[static_cast<size_t>(m)], 0) << "dip at sample " << m;
  }
  EXPECT_GE(fired, static_cast<int>(dips.size()) - 1);  // the dips do fool the plain detector
  const double f1_plain = ScoreDetection(plain.stance, s.stance).f1;
  const double f1_filtered = ScoreDetection(filtered.stance, s.stance).f1;
  EXPECT_GT(f1_filtered, f1_plain);
  EXPECT_GT(f1_filtered, 0.9);
}

TEST(GaitPerSample, FollowsEvents) {
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(10, 0.0, 9.0);
  const auto g = GaitPerSample(t, {2.0, 5.5}, {Gait::kRun, Gait::kUphill});
  EXPECT_EQ(g[0], Gait::kRun);  // before the first event
  EXPECT_EQ(g[5], Gait::kRun);
  EXPECT_EQ(g[6], Gait::kUphill);
}

// Real stance is not perfectly still: rolling and impacts raise the statistic's floor, more at
// speed. A synthetic walk at two speeds with stance "micro-motion" that grows with speed:
// a fixed threshold tuned on the slow walk misses the fast stances; the adaptive one does not.
SyntheticFoot WalkWithStanceMotion(double speed_factor, unsigned seed) {
  SyntheticFootConfig c;
  c.strides = 12;
  c.period_s = 1.2 / speed_factor;
  c.length_m = 0.9 * std::sqrt(speed_factor);
  SyntheticFoot s = MakeSyntheticFoot(c);
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  const double floor_a = 0.002, floor_w = 0.0005;  // sensor noise
  for (Eigen::Index k = 0; k < s.imu.size(); ++k) {
    const bool moving_stance = s.stance[static_cast<size_t>(k)] && s.imu.t[k] > c.still_s;
    const double ka = moving_stance ? 0.05 * speed_factor * speed_factor : 1.0;
    for (int j = 0; j < 3; ++j) {
      s.imu.acc(k, j) += floor_a * nd(rng) + (moving_stance ? ka * nd(rng) : 0.0);
      s.imu.gyro(k, j) += floor_w * nd(rng) + (moving_stance ? 0.01 * speed_factor * speed_factor * nd(rng) : 0.0);
    }
  }
  return s;
}

double F1(const SyntheticFoot& s, const DetectorParams& p) {
  DetectorConfig c;
  c.per_gait[Gait::kWalk] = p;
  const StanceDetection d = DetectStance(s.imu, {}, c, 200, "synthetic");
  return ScoreDetection(d.stance, s.stance).f1;
}

TEST(AdaptiveThreshold, StaysRightAcrossSpeedsWhereAFixedThresholdFails) {
  const SyntheticFoot slow = WalkWithStanceMotion(1.0, 5), fast = WalkWithStanceMotion(2.5, 6);
  DetectorParams p;
  p.sigma_a_mps2 = 0.01;
  p.sigma_w_radps = 0.01;
  p.g_mps2 = 9.80665;
  // Fixed: the best threshold for the slow walk (grid), then applied to the fast one.
  double best_f1 = 0, best_thr = 0;
  for (double e = 0; e <= 8; e += 0.25) {
    p.threshold = std::pow(10.0, e);
    const double f = F1(slow, p);
    if (f > best_f1) { best_f1 = f; best_thr = p.threshold; }
  }
  p.threshold = best_thr;
  const double fixed_slow = F1(slow, p), fixed_fast = F1(fast, p);
  DetectorParams a = p;
  a.mode = ThresholdMode::kAdaptive;
  a.adaptive_window_s = 1.5;
  a.adaptive_margin_log10 = 1.0;
  const double adapt_slow = F1(slow, a), adapt_fast = F1(fast, a);
  EXPECT_GT(fixed_slow, 0.9);
  EXPECT_LT(fixed_fast, 0.6) << "the fast walk should defeat the slow walk's fixed threshold";
  EXPECT_GT(adapt_slow, 0.85);
  EXPECT_GT(adapt_fast, 0.85);
}

}  // namespace
}  // namespace vins::ins
