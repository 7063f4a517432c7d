// HuGaDB thigh -> foot windows (split strides, left-leg mirror, saturation mask), the paired
// training-batch augmentation of the regressor, and the config keys that drive them.
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "vins/common/errors.hpp"
#include "vins/train/regress_config.hpp"
#include "vins/train/regress_hugadb.hpp"
#include "vins/train/regress_trainer.hpp"

namespace vt = vins::train;
namespace fs = std::filesystem;

namespace {

const char* kSuffix[6] = {"acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z"};

// Two legs, thigh and foot: value = 100 * side + 10 * sensor + channel + 0.001 * row, so every
// entry says where it came from; the right foot is saturated on row 3.
vt::CsvTable SyntheticTable(int rows) {
  vt::CsvTable t;
  const char* sides[2] = {"right", "left"};
  const char* locs[2] = {"thigh", "foot"};
  for (int s = 0; s < 2; ++s)
    for (int l = 0; l < 2; ++l)
      for (const char* c : kSuffix) t.columns.push_back(std::string(sides[s]) + "_" + locs[l] + "_" + c);
  for (int s = 0; s < 2; ++s)
    for (int l = 0; l < 2; ++l) t.columns.push_back(std::string(sides[s]) + "_" + locs[l] + "_saturated");
  for (int r = 0; r < rows; ++r) {
    std::vector<double> row;
    for (int s = 0; s < 2; ++s)
      for (int l = 0; l < 2; ++l)
        for (int c = 0; c < 6; ++c) row.push_back(100.0 * s + 10.0 * l + c + 0.001 * r);
    for (int s = 0; s < 2; ++s)
      for (int l = 0; l < 2; ++l) row.push_back(s == 0 && l == 1 && r == 3 ? 1.0 : 0.0);
    t.rows.push_back(row);
  }
  return t;
}

}  // namespace

TEST(HugadbWindows, StrideMirrorAndSaturationMask) {
  const vt::CsvTable t = SyntheticTable(20);
  vt::HugadbConfig cfg;
  cfg.window = 8;
  cfg.left_mirror = {1, -1, 1, -1, 1, -1};
  const vt::RegressWindows r = vt::HugadbFileWindows(t, "synthetic", cfg, "right", 4);
  ASSERT_EQ(r.size(), 4);  // (20 - 8) / 4 + 1
  // Window 1 starts at row 4: right thigh channel 2 and right foot channel 5, unmirrored.
  EXPECT_NEAR(r.X[1][0][2].item<float>(), 2.004, 1e-4);
  EXPECT_NEAR(r.Y[1][0][5].item<float>(), 15.004, 1e-4);
  // Row 3 (foot saturated) is invalid in window 0 only.
  EXPECT_EQ(r.valid[0][3].item<uint8_t>(), 0);
  EXPECT_EQ(r.valid[0][2].item<uint8_t>(), 1);
  EXPECT_EQ(r.valid.sum().item<int64_t>(), 4 * 8 - 1);

  const vt::RegressWindows l = vt::HugadbFileWindows(t, "synthetic", cfg, "left", 6);
  ASSERT_EQ(l.size(), 3);  // (20 - 8) / 6 + 1
  // Left leg: both sensors get the mirror's signs (acc y, gyro x, gyro z flipped).
  for (int c = 0; c < 6; ++c) {
    const double sign = cfg.left_mirror[static_cast<size_t>(c)];
    EXPECT_NEAR(l.X[2][1][c].item<float>(), sign * (100 + c + 0.013), 1e-3) << c;
    EXPECT_NEAR(l.Y[2][1][c].item<float>(), sign * (110 + c + 0.013), 1e-3) << c;
  }
  EXPECT_EQ(l.valid.sum().item<int64_t>(), 3 * 8);

  // Back in the sensor's frame: the raw values again; right-leg windows untouched.
  const torch::Tensor both = torch::cat({r.Y, l.Y}, 0);
  const torch::Tensor left = torch::cat({torch::zeros({4}, torch::kUInt8), torch::ones({3}, torch::kUInt8)});
  const torch::Tensor own = vt::HugadbSensorFrame(both, left, cfg);
  EXPECT_TRUE(torch::equal(own.slice(0, 0, 4), r.Y));
  vt::HugadbConfig plain = cfg;
  plain.left_mirror.clear();
  EXPECT_TRUE(torch::allclose(own.slice(0, 4), vt::HugadbFileWindows(t, "synthetic", plain, "left", 6).Y));
  EXPECT_TRUE(torch::equal(vt::HugadbSensorFrame(both, left, plain), both));
}

TEST(HugadbWindows, LoadSplitsByFileWithTrainStride) {
  const fs::path dir = fs::temp_directory_path() / ("hugadb_test." + std::to_string(::getpid()));
  fs::create_directories(dir);
  const vt::CsvTable t = SyntheticTable(40);
  for (const char* name : {"a_00.csv", "b_00.csv", "c_00-Test.csv"}) {
    std::ofstream out(dir / name);
    for (size_t c = 0; c < t.columns.size(); ++c) out << (c ? "," : "") << t.columns[c];
    out << "\n";
    for (const auto& row : t.rows) {
      for (size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << row[c];
      out << "\n";
    }
  }
  vt::HugadbConfig cfg;
  cfg.window = 8;
  cfg.stride = 8;
  cfg.train_stride = 2;
  cfg.val_files = {"b_00.csv"};
  cfg.left_mirror = {1, -1, 1, -1, 1, -1};
  const vt::HugadbSplits s = vt::LoadHugadb(dir.string(), cfg);
  EXPECT_EQ(s.train_files, std::vector<std::string>{"a_00.csv"});
  EXPECT_EQ(s.val_files, std::vector<std::string>{"b_00.csv"});
  EXPECT_EQ(s.test_files, std::vector<std::string>{"c_00-Test.csv"});
  EXPECT_EQ(s.train.size(), 2 * ((40 - 8) / 2 + 1));  // both legs, train_stride
  EXPECT_EQ(s.val.size(), 2 * ((40 - 8) / 8 + 1));    // both legs, stride
  EXPECT_EQ(s.test.size(), 2 * ((40 - 8) / 8 + 1));
  ASSERT_EQ(s.test_left.numel(), s.test.size());
  EXPECT_EQ(s.test_left.sum().item<int64_t>(), s.test.size() / 2);  // right first, then left
  EXPECT_EQ(s.test_left[0].item<uint8_t>(), 0);
  EXPECT_EQ(s.test_left[s.test.size() - 1].item<uint8_t>(), 1);
  EXPECT_LT(s.test.Y[s.test.size() - 1][0][1].item<float>(), 0);  // left foot acc y mirrored
  cfg.val_files = {"missing.csv"};
  EXPECT_THROW(vt::LoadHugadb(dir.string(), cfg), vins::InputError);
  fs::remove_all(dir);
}

TEST(HugadbWindows, MirrorAlignsTheLegsOnTheRealFiles) {
  // The mirror's claim on the data: gravity's lateral share in the foot sensor (acc y, mean
  // over a file) has opposite signs on the two legs in the raw files and the same sign after
  // the mirror, in every file where it is clearly non-zero.
  const fs::path dir = fs::path(VINS_REAL_DATA_DIR) / "hugadb_walking";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no " << dir << " (real data not on this machine)";
  vt::HugadbConfig cfg, raw;
  cfg.left_mirror = {1, -1, 1, -1, 1, -1};
  int files = 0, agree = 0, opposite = 0;
  for (const char* f : {"HuGaDB_v1_walking_01_00.csv", "HuGaDB_v1_walking_04_00.csv",
                        "HuGaDB_v1_walking_14_00.csv"}) {
    const vt::CsvTable t = vt::ReadNumericCsv((dir / f).string());
    const vt::RegressWindows r = vt::HugadbFileWindows(t, f, cfg, "right", 64);
    const vt::RegressWindows l = vt::HugadbFileWindows(t, f, cfg, "left", 64);
    const double ry = r.Y.select(2, 1).mean().item<double>(), ly = l.Y.select(2, 1).mean().item<double>();
    const double ly_raw = vt::HugadbFileWindows(t, f, raw, "left", 64).Y.select(2, 1).mean().item<double>();
    ++files;
    agree += ry < -1.0 && ly < -1.0;  // right foot acc y about -3..-5 m/s^2
    opposite += ly_raw > 1.0;
  }
  EXPECT_EQ(agree, files);
  EXPECT_EQ(opposite, files);
}

TEST(RegressAugment, TimeScalePairsInputOutputAndMask) {
  torch::manual_seed(3);
  const int64_t B = 16, W = 32;
  vt::RegressWindows b;
  b.X = torch::randn({B, W, 6});
  b.Y = 2 * b.X + 1;  // pointwise map: any paired resampling keeps it
  b.valid = torch::ones({B, W}, torch::kUInt8);
  b.valid.index_put_({torch::indexing::Slice(), 10}, 0);
  vt::ImuAugmentConfig a = vt::ImuAugmentConfig::None();
  a.probability = 1;
  a.time_scale = 0.2;
  const vt::RegressWindows r = vt::AugmentRegressBatch(b, a);
  EXPECT_TRUE(torch::allclose(r.Y, 2 * r.X + 1, 1e-4, 1e-4));
  EXPECT_FALSE(torch::allclose(r.X, b.X));  // it did resample
  // An invalid sample spreads only to the resampled positions between its neighbours
  // (an open interval of 2 samples: 1 to 3 positions at spacing 0.8..1.2).
  const int64_t invalid = (r.valid == 0).sum().item<int64_t>();
  EXPECT_GE(invalid, B);
  EXPECT_LE(invalid, 3 * B);
  EXPECT_EQ((r.valid.slice(1, 0, 5) == 0).sum().item<int64_t>(), 0);

  // Rotation and noise act on the input alone; probability 0 leaves the batch as it is.
  a = vt::ImuAugmentConfig::None();
  a.probability = 1;
  a.rotation_deg = 10;
  a.noise_acc = 0.1;
  const vt::RegressWindows q = vt::AugmentRegressBatch(b, a);
  EXPECT_TRUE(torch::equal(q.Y, b.Y));
  EXPECT_TRUE(torch::equal(q.valid, b.valid));
  EXPECT_FALSE(torch::allclose(q.X, b.X));
  const vt::RegressWindows none = vt::AugmentRegressBatch(b, vt::ImuAugmentConfig::None());
  EXPECT_TRUE(torch::equal(none.X, b.X));
}

TEST(HugadbConfig, ReadsMirrorTrainStrideAndAugment) {
  const fs::path p = fs::temp_directory_path() / ("hugadb_cfg." + std::to_string(::getpid()) + ".yaml");
  auto write = [&](const std::string& extra_hugadb, const std::string& tail) {
    std::ofstream(p) << "model: {channels: 8}\ntrain: {epochs: 2}\nridge: {lambdas: [1]}\n"
                     << "hugadb:\n  window: 32\n" << extra_hugadb << tail;
  };
  vt::HugadbConfig h;
  write("", "");
  vt::RegressConfig c = vt::LoadRegressConfig(p.string(), &h);
  EXPECT_EQ(c.train.augment.probability, 0);  // absent: no augmentation, as before
  EXPECT_TRUE(h.left_mirror.empty());
  EXPECT_EQ(h.TrainStride(), h.stride);

  write("  train_stride: 4\n  left_mirror: [1, -1, 1, -1, 1, -1]\n",
        "augment: {probability: 1, rotation_deg: 8, noise_gyro: 0.01}\n");
  h = vt::HugadbConfig();
  c = vt::LoadRegressConfig(p.string(), &h);
  EXPECT_EQ(h.TrainStride(), 4);
  EXPECT_EQ(h.left_mirror.size(), 6u);
  EXPECT_DOUBLE_EQ(c.train.augment.rotation_deg, 8);
  EXPECT_DOUBLE_EQ(c.train.augment.noise_gyro, 0.01);
  EXPECT_DOUBLE_EQ(c.train.augment.time_scale, 0);  // unset keys stay off

  write("  left_mirror: [1, -1, 1]\n", "");
  EXPECT_THROW(vt::LoadRegressConfig(p.string(), &h), vins::InputError);
  write("  left_mirror: [1, -1, 1, -1, 1, 0.5]\n", "");
  EXPECT_THROW(vt::LoadRegressConfig(p.string(), &h), vins::InputError);
  write("", "augment: {rotation_deg: 90}\n");
  EXPECT_THROW(vt::LoadRegressConfig(p.string(), &h), vins::InputError);
  write("", "augment: {spin: 1}\n");
  EXPECT_THROW(vt::LoadRegressConfig(p.string(), &h), vins::InputError);
  fs::remove(p);
}

TEST(HugadbConfig, ShippedConfigLoads) {
  vt::HugadbConfig h;
  const vt::RegressConfig c =
      vt::LoadRegressConfig(std::string(VINS_SOURCE_DIR) + "/configs/hugadb.yaml", &h);
  EXPECT_EQ(h.left_mirror, (std::vector<double>{1, -1, 1, -1, 1, -1}));
  EXPECT_GT(c.train.augment.probability, 0);
  EXPECT_TRUE(c.model.AcceptsWindow(h.window));
}
