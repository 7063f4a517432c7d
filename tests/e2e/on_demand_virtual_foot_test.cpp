// OnDemandVirtualFoot (runtime/on_demand_virtual_foot.hpp): the virtual foot IMU is computed
// only while the fusion switch is on (plus its warm-up and idle tail), never ahead of the scan
// time, and a missing model is an InputError naming the file. Tiny random exports: this checks
// the gating, not the model's accuracy (pipeline_e2e_test does that end to end).
#include <gtest/gtest.h>

#include <filesystem>

#include "../infer/virtual_imu_fixture.hpp"
#include "vins/common/errors.hpp"
#include "vins/models/senet.hpp"
#include "vins/models/senet_export.hpp"
#include "vins/runtime/on_demand_virtual_foot.hpp"

namespace vins::runtime {
namespace {

constexpr double kRate = 50.0;
constexpr int kWindow = 32;

std::string MakeModels(const std::string& name) {
  const std::string dir = testing_vimu::TempDir(name);
  std::map<std::string, std::string> files;
  uint64_t seed = 1;
  for (const char* g : {"walk", "run", "uphill", "downhill"}) {
    models::ResNetGru m = testing_vimu::MakeModel(seed++);
    files[g] = testing_vimu::ExportModel(m, dir, g, kWindow, kRate);
  }
  testing_vimu::WriteManifest(dir, files, kWindow, kRate);
  torch::manual_seed(5);
  models::SENetOptions o;
  o.channels = 8;
  o.blocks = 1;
  o.kernel = 3;
  o.reduction = 2;
  models::SENet net(o);
  net->eval();
  models::ExportMetadata meta;
  meta.window = kWindow;
  meta.rate_hz = kRate;
  meta.classes = {"walk", "run", "uphill", "downhill"};
  meta.normalization.mean = {0, 0, 9.8, 0, 0, 0};
  meta.normalization.std = {2, 2, 2, 0.5, 0.5, 0.5};
  models::SaveSENetExport(*net, meta, dir + "/gait_classifier.pt");
  return dir;
}

Recording TorsoRecording(double seconds) {
  Recording rec;
  const Eigen::Index n = static_cast<Eigen::Index>(seconds * kRate);
  rec.torso.nominal_rate_hz = kRate;
  rec.torso.Resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = i / kRate;
    rec.torso.t[i] = t;
    rec.torso.acc.row(i) << std::sin(6.0 * t), 0.3 * std::cos(6.0 * t), 9.81 + std::sin(12.0 * t);
    rec.torso.gyro.row(i) << 0.2 * std::sin(6.0 * t), 0.1 * std::cos(3.0 * t), 0.05;
  }
  return rec;
}

ins::NavigatorConfig NavConfig() {
  ins::NavigatorConfig c;
  c.rate_hz = kRate;
  ins::DetectorParams p;
  p.kind = ins::DetectorKind::kMeanAngularRate;
  p.window = 3;
  p.threshold = 0.3;
  for (Gait g : {Gait::kWalk, Gait::kRun, Gait::kUphill, Gait::kDownhill}) c.detector.per_gait[g] = p;
  return c;
}

TEST(OnDemandVirtualFoot, ComputesOnlyWhileTheSwitchIsOnPlusWarmupAndIdleTail) {
  const std::string dir = MakeModels("on_demand_gating");
  const Recording rec = TorsoRecording(120.0);
  OnDemandOptions opt;
  opt.schedule.warmup_s = 6.0;
  opt.schedule.chunk_s = 0.5;
  opt.schedule.idle_off_s = 10.0;
  opt.schedule.horizon_s = 30.0;
  OnDemandVirtualFoot od(rec, dir, NavConfig(), opt, "test");
  fusion::StrideVelocityTrack track({});
  const double scan = 0.1;
  auto run = [&](double from, double to, bool active) {
    for (double t = from; t < to - 1e-9; t += scan) {
      od.Update(t, active, track);
      // Never ahead of the scan: at most the torso samples up to t were synthesized.
      ASSERT_LE(od.stats().synthesized_samples, static_cast<Eigen::Index>(t * kRate) + 1);
    }
  };
  run(0.0, 30.0, false);  // LINS healthy: nothing computed
  EXPECT_EQ(od.stats().synthesized_samples, 0);
  EXPECT_EQ(od.stats().segments, 0);

  run(30.0, 40.0, true);  // on at 30 s: from 24 s (warm-up) to 40 s
  EXPECT_EQ(od.stats().segments, 1);
  EXPECT_NEAR(static_cast<double>(od.stats().synthesized_samples), 16.0 * kRate, 0.6 * kRate);

  run(40.0, 70.0, false);  // off: the segment runs on for idle_off_s (to ~50 s), then stops
  EXPECT_NEAR(static_cast<double>(od.stats().synthesized_samples), 26.0 * kRate, 0.6 * kRate);
  const Eigen::Index after_close = od.stats().synthesized_samples;
  run(70.0, 80.0, false);
  EXPECT_EQ(od.stats().synthesized_samples, after_close);

  run(80.0, 85.0, true);  // a second segment with its own warm-up (74-85 s)
  EXPECT_EQ(od.stats().segments, 2);
  EXPECT_NEAR(static_cast<double>(od.stats().synthesized_samples - after_close), 11.0 * kRate, 0.6 * kRate);
  EXPECT_GT(od.stats().synth_ms, 0.0);
  EXPECT_LT(static_cast<double>(od.stats().synthesized_samples) / od.stats().torso_samples, 0.35);
  EXPECT_FALSE(od.GaitTimelineCsv().empty());
}

TEST(OnDemandVirtualFoot, MissingClassifierIsAnInputErrorNamingTheFile) {
  const std::string dir = MakeModels("on_demand_missing");
  std::filesystem::remove(dir + "/gait_classifier.pt");
  const Recording rec = TorsoRecording(5.0);
  try {
    OnDemandVirtualFoot od(rec, dir, NavConfig(), OnDemandOptions{}, "test");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gait_classifier.pt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vins::runtime
