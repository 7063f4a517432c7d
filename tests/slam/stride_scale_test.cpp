// The stride-speed calibration against LINS (slam/include/vins/fusion/stride_scale.hpp):
// it recovers a known stride-length error from LiDAR-held stretches only, waits for a VINS run
// to age, ignores cut-short strides, and stays at 1 where it has nothing to go on.
#include <gtest/gtest.h>

#include <vector>

#include "vins/fusion/stride_scale.hpp"
#include "vins/fusion/vins_fusion.hpp"

namespace vins::fusion {
namespace {

constexpr double kSpeed = 0.8;   // [m/s] the torso's true speed along world x
constexpr double kStride = 0.5;  // [s]

// Strides of one VINS run from t0 to t1 whose length is `length_factor` of the true one.
std::vector<ins::StrideResult> StrideRun(double t0, double t1, double length_factor) {
  std::vector<ins::StrideResult> v;
  for (double t = t0; t + kStride <= t1 + 1e-9; t += kStride) {
    ins::StrideResult s;
    s.t_begin = t;
    s.t_end = t + kStride;
    s.duration_s = kStride;
    s.displacement_w = Eigen::Vector3d(length_factor * kSpeed * kStride, 0, 0);
    v.push_back(s);
  }
  return v;
}

// LINS's posteriors at 10 Hz on the true path, all with the same `good`.
void FeedPoses(StrideScaleCalibration& c, double t0, double t1, bool good) {
  for (double t = t0; t <= t1 + 1e-9; t += 0.1) c.AddPose(t, Eigen::Vector3d(kSpeed * t, 0, 0), good);
}

StrideScaleConfig On() {
  StrideScaleConfig cfg;
  cfg.enabled = true;
  EXPECT_EQ(cfg.Validate(), "");
  return cfg;
}

TEST(StrideScale, RecoversAStrideLengthErrorWhereTheLidarHolds) {
  StrideScaleCalibration c(On());
  FeedPoses(c, 0, 20, true);
  StrideVelocityTrack track(StrideRun(0, 20, 0.9));  // VINS 10 % short
  c.Update(track, 20);
  EXPECT_NEAR(c.scale(), 1 / 0.9, 1e-9);
  // Only strides ending min_run_age_s (6 s) or more after the run's first stance count: the
  // 29 ending at 6, 6.5, ..., 20 s.
  EXPECT_NEAR(c.calibrated_distance_m(), 29 * 0.9 * kSpeed * kStride, 1e-9);
}

TEST(StrideScale, UsesNoStrideOverAScanTheLidarDidNotHold) {
  StrideScaleCalibration c(On());
  FeedPoses(c, 0, 20, false);
  c.Update(StrideVelocityTrack(StrideRun(0, 20, 0.9)), 20);
  EXPECT_EQ(c.scale(), 1.0);
  EXPECT_EQ(c.calibrated_distance_m(), 0.0);
}

TEST(StrideScale, WaitsUntilTheVinsRunHasAged) {
  StrideScaleCalibration c(On());
  FeedPoses(c, 0, 30, true);
  // A run 0..5.5 s (all young), a gap, a second run from 10 s: young until 16 s.
  std::vector<ins::StrideResult> v = StrideRun(0, 5.5, 0.9), w = StrideRun(10, 15.5, 0.9);
  v.insert(v.end(), w.begin(), w.end());
  c.Update(StrideVelocityTrack(v), 30);
  EXPECT_EQ(c.scale(), 1.0);
  EXPECT_EQ(c.calibrated_distance_m(), 0.0);
}

TEST(StrideScale, NeedsMinDistanceAndIsClamped) {
  StrideScaleConfig cfg = On();
  StrideScaleCalibration few(cfg);
  FeedPoses(few, 0, 10, true);
  few.Update(StrideVelocityTrack(StrideRun(0, 10, 0.9)), 10);  // 9 aged strides: 3.2 m < 5 m
  EXPECT_GT(few.calibrated_distance_m(), 0.0);
  EXPECT_EQ(few.scale(), 1.0);
  StrideScaleCalibration far(cfg);
  FeedPoses(far, 0, 30, true);
  far.Update(StrideVelocityTrack(StrideRun(0, 30, 0.5)), 30);  // a factor of 2: clamped
  EXPECT_NEAR(far.scale(), 1.0 + cfg.max_correction, 1e-12);
}

TEST(StrideScale, ACutShortStrideDoesNotMoveIt) {
  // Every third stride reported as 0.14 s long though it carries a whole stride's displacement
  // (the detector's split, seen on the seed-1 campus): LINS's chord over 0.14 s is short.
  std::vector<ins::StrideResult> v = StrideRun(0, 30, 0.9);
  for (std::size_t i = 0; i < v.size(); i += 3) v[i].duration_s = 0.14;
  StrideScaleCalibration c(On());
  FeedPoses(c, 0, 30, true);
  c.Update(StrideVelocityTrack(v), 30);
  EXPECT_NEAR(c.scale(), 1 / 0.9, 1e-9);
}

TEST(StrideScale, TakesOnlyStridesFinalByThenAndEachOnce) {
  StrideScaleCalibration c(On());
  FeedPoses(c, 0, 20, true);
  StrideVelocityTrack track(StrideRun(0, 20, 0.9));
  c.Update(track, 12);
  const double d12 = c.calibrated_distance_m();
  EXPECT_NEAR(d12, 13 * 0.9 * kSpeed * kStride, 1e-9);  // the strides ending 6, 6.5, ..., 12 s
  c.Update(track, 12);
  EXPECT_EQ(c.calibrated_distance_m(), d12);
  c.Update(track, 20);
  EXPECT_NEAR(c.calibrated_distance_m(), 29 * 0.9 * kSpeed * kStride, 1e-9);
}

TEST(StrideScale, OffByDefaultAndValidated) {
  StrideScaleCalibration off{StrideScaleConfig{}};
  FeedPoses(off, 0, 20, true);
  off.Update(StrideVelocityTrack(StrideRun(0, 20, 0.9)), 20);
  EXPECT_EQ(off.scale(), 1.0);
  StrideScaleConfig cfg = On();
  cfg.window_m = 1;
  EXPECT_NE(cfg.Validate().find("window_m"), std::string::npos);
  cfg = On();
  cfg.max_correction = 1.5;
  EXPECT_NE(cfg.Validate().find("max_correction"), std::string::npos);
  FusionConfig f;
  f.stride_scale = cfg;
  EXPECT_NE(f.Validate().find("stride_scale.max_correction"), std::string::npos);
}

}  // namespace
}  // namespace vins::fusion
