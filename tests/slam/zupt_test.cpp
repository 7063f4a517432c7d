// The whole VINS (alignment, detection, ESKF + ZUPT, strides) against synthetic truth:
// a perfect IMU reproduces the trajectory and its strides; with IMU noise the errors stay
// consistent with the filter's covariance; bad inputs are clear InputErrors.
#include <gtest/gtest.h>

#include <random>

#include "vins/common/errors.hpp"
#include "vins/ins/rotation.hpp"
#include "vins/ins/synthetic_foot.hpp"
#include "vins/ins/zupt_navigator.hpp"
#include "synthetic_nav_config.hpp"

namespace vins::ins {
namespace {

using testing::PerfectFootConfig;

TEST(ZuptNavigator, PerfectImuReproducesTrajectoryAndStrides) {
  SyntheticFootConfig sc;
  sc.strides = 12;
  sc.turn_rad = 0.1;
  const SyntheticFoot s = MakeSyntheticFoot(sc);
  const ZuptResult r = RunZuptNavigator(s.imu, {}, PerfectFootConfig(sc.rate_hz), "synthetic");
  ASSERT_EQ(r.samples.size(), static_cast<size_t>(s.imu.size()));
  double max_err = 0;
  for (size_t k = 0; k < r.samples.size(); ++k)
    max_err = std::max(max_err, (r.samples[k].p_w - s.p_w[k]).norm());
  EXPECT_LT(max_err, 0.01) << "over " << sc.strides * sc.length_m << " m";
  // Stance detected where the truth is in stance (except the detector window at the edges).
  long agree = 0;
  for (size_t k = 0; k < r.samples.size(); ++k) agree += r.samples[k].stance == (s.stance[k] != 0);
  EXPECT_GT(double(agree) / double(r.samples.size()), 0.97);
  // Strides: from the still start to each landing, with the true length, period and turn
  // (the first stride's duration also holds the initial still period).
  ASSERT_EQ(r.strides.size(), static_cast<size_t>(sc.strides));
  for (size_t i = 0; i < r.strides.size(); ++i) {
    const StrideResult& st = r.strides[i];
    EXPECT_NEAR(st.displacement_w.head<2>().norm(), sc.length_m, 0.01);
    EXPECT_NEAR(st.displacement_w.z(), 0.0, 0.005);
    if (i > 0) {
      EXPECT_NEAR(st.duration_s, sc.period_s, 0.011);
    }
    EXPECT_NEAR(st.heading_change_rad, sc.turn_rad, 1e-3);
  }
}

TEST(ZuptNavigator, NoisyImuErrorsConsistentWithCovariance) {
  // Monte Carlo: white noise of the filter's own per-sample sigmas; ZUPT on the true stance
  // labels (a perfect detector). The average NEES of velocity and roll/pitch over runs and
  // times must match its dimension (5) within sampling error, and horizontal position error
  // must stay within 3 sigma of the filter's covariance.
  SyntheticFootConfig sc;
  sc.strides = 8;
  NavigatorConfig c = PerfectFootConfig(sc.rate_hz);
  c.noise.sigma_acc_mps2 = 0.05;
  c.noise.sigma_gyro_radps = 0.002;
  c.noise.sigma_zupt_mps = 0.01;
  c.init.sigma_att_rad = 0.002;
  c.alignment.max_acc_std_mps2 = 0.5;
  c.detector.per_gait[Gait::kWalk].threshold = 1e9;  // overridden below by true labels
  const SyntheticFoot truth = MakeSyntheticFoot(sc);
  std::mt19937 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  double nees_sum = 0;
  long nees_count = 0, outside_3sigma = 0, pos_count = 0;
  for (int run = 0; run < 20; ++run) {
    ImuStream imu = truth.imu;
    for (Eigen::Index k = 0; k < imu.size(); ++k)
      for (int j = 0; j < 3; ++j) {
        imu.acc(k, j) += c.noise.sigma_acc_mps2 * n01(rng);
        imu.gyro(k, j) += c.noise.sigma_gyro_radps * n01(rng);
      }
    // Filter by hand with the true stance (the navigator's detector is tested elsewhere).
    Eskf f(c.noise, c.init, GravityModel{9.80665});
    f.state().q_w_b = truth.q_w_b[0];
    for (Eigen::Index k = 1; k < imu.size(); ++k) {
      f.Predict(imu.acc.row(k).transpose(), imu.gyro.row(k).transpose(), imu.t[k] - imu.t[k - 1]);
      const size_t ks = static_cast<size_t>(k);
      if (truth.stance[ks]) f.UpdateZeroVelocity();
      if (k % 50 != 0) continue;
      Eigen::Matrix<double, 5, 1> e;
      e.head<3>() = f.state().v_w - truth.v_w[ks];
      const Eigen::Vector3d dth = LogQuat(truth.q_w_b[ks] * f.state().q_w_b.conjugate());
      e.tail<2>() = dth.head<2>();
      Eigen::Matrix<double, 5, 5> P;
      P.topLeftCorner<3, 3>() = f.P().block<3, 3>(kV, kV);
      P.topRightCorner<3, 2>() = f.P().block<3, 2>(kV, kTheta);
      P.bottomLeftCorner<2, 3>() = f.P().block<2, 3>(kTheta, kV);
      P.bottomRightCorner<2, 2>() = f.P().block<2, 2>(kTheta, kTheta);
      nees_sum += e.dot(P.ldlt().solve(e));
      ++nees_count;
      for (int j = 0; j < 2; ++j) {
        const double err = f.state().p_w[j] - truth.p_w[ks][j];
        outside_3sigma += std::abs(err) > 3 * std::sqrt(f.P()(kP + j, kP + j));
        ++pos_count;
      }
    }
  }
  const double anees = nees_sum / double(nees_count);
  EXPECT_GT(anees, 5 * 0.7) << "filter too pessimistic";
  EXPECT_LT(anees, 5 * 1.4) << "filter overconfident";
  EXPECT_LT(double(outside_3sigma) / double(pos_count), 0.03);
}

TEST(ZuptNavigator, SampleRateDifferentFromConfigIsAnInputError) {
  const SyntheticFoot s = MakeSyntheticFoot(SyntheticFootConfig{});
  NavigatorConfig c = PerfectFootConfig(100);  // data at 200 Hz
  try {
    RunZuptNavigator(s.imu, {}, c, "foot.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample rate"), std::string::npos) << e.what();
  }
}

TEST(ZuptNavigator, GaitWithoutThresholdsIsAnInputError) {
  const SyntheticFoot s = MakeSyntheticFoot(SyntheticFootConfig{});
  std::vector<Gait> gait(static_cast<size_t>(s.imu.size()), Gait::kWalk);
  for (size_t k = gait.size() / 2; k < gait.size(); ++k) gait[k] = Gait::kRun;
  try {
    RunZuptNavigator(s.imu, gait, PerfectFootConfig(200), "rec.h5");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'run' has no zero-velocity detector"), std::string::npos)
        << e.what();
  }
}

TEST(ZuptNavigator, DecimatedCovarianceKeepsAccuracy) {
  SyntheticFootConfig sc;
  sc.strides = 12;
  const SyntheticFoot s = MakeSyntheticFoot(sc);
  NavigatorConfig c = PerfectFootConfig(sc.rate_hz);
  c.covariance_step = 4;
  const ZuptResult r = RunZuptNavigator(s.imu, {}, c, "synthetic");
  EXPECT_LT((r.samples.back().p_w - s.p_w.back()).norm(), 0.02);
}

}  // namespace
}  // namespace vins::ins
