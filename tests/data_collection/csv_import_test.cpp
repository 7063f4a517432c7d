// CSV import: the default layout, configured layouts and units, errors, and every real file in
// ../shared/data/real (skipped with a message where that folder is absent).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "vins/common/errors.hpp"
#include "vins/data/csv_import.hpp"
#include "vins/data/recording_io.hpp"

#include <sys/wait.h>

namespace vins {
namespace {

namespace fs = std::filesystem;

class CsvImportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vins_csv_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
};

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(CsvImportTest, DefaultLayoutIgnoresExtraColumns) {
  std::string csv = "t,acc_x,acc_y,acc_z,gyro_x,gyro_y,gyro_z,extra\n";
  for (int i = 0; i < 50; ++i)
    csv += std::to_string(0.005 * i) + ",0.1,0.2,9.8,0.01,0.02," + std::to_string(0.001 * i) + ",x\n";
  const auto s = ImportImuCsv(Write("a.csv", csv), CsvImportConfig{});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].size(), 50);
  EXPECT_DOUBLE_EQ(s[0].acc(3, 2), 9.8);
  EXPECT_DOUBLE_EQ(s[0].gyro(10, 2), 0.01);
  EXPECT_DOUBLE_EQ(s[0].t(2), 0.01);
  EXPECT_NEAR(s[0].nominal_rate_hz, 200, 1e-9);
}

TEST_F(CsvImportTest, UnitsAndSampleIndexFromConfig) {
  std::string csv = "idx,ax,ay,az,wx,wy,wz\n";
  for (int i = 0; i < 40; ++i) csv += std::to_string(i) + ",0,0,1.0,90,0,-180\n";
  const std::string cfg = Write("c.yaml",
                                "time: {sample_column: idx, rate_hz: 100}\n"
                                "streams:\n  - {name: foot, acc: [ax, ay, az], gyro: [wx, wy, wz],"
                                " acc_units: g, gyro_units: deg/s}\n");
  const auto s = ImportImuCsv(Write("b.csv", csv), LoadCsvImportConfig(cfg));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].clock, "foot");
  EXPECT_NEAR(s[0].acc(5, 2), 9.80665, 1e-12);
  EXPECT_NEAR(s[0].gyro(5, 0), M_PI / 2, 1e-12);
  EXPECT_NEAR(s[0].gyro(5, 2), -M_PI, 1e-12);
  EXPECT_NEAR(s[0].t(7), 0.07, 1e-12);
  EXPECT_DOUBLE_EQ(s[0].nominal_rate_hz, 100);
}

TEST_F(CsvImportTest, MillisecondTimestamps) {
  std::string csv = "time_ms,acc_x,acc_y,acc_z,gyro_x,gyro_y,gyro_z\n";
  for (int i = 0; i < 10; ++i) csv += std::to_string(10 * i) + ",0,0,9.81,0,0,0\n";
  const auto s = ImportImuCsv(Write("m.csv", csv),
                              LoadCsvImportConfig(Write("m.yaml", "time: {column: time_ms, units: ms}\n")));
  EXPECT_NEAR(s[0].t(3), 0.03, 1e-12);
}

TEST_F(CsvImportTest, FilesSayWhichCsvsTheLayoutDescribes) {
  EXPECT_TRUE(CsvImportConfig{}.Covers("/any/dir/log.csv"));  // default: every CSV
  const CsvImportConfig c =
      LoadCsvImportConfig(Write("f.yaml", "files: [robot_torso.csv, 'leg_*.csv']\n"));
  EXPECT_TRUE(c.Covers((dir_ / "robot_torso.csv").string()));
  EXPECT_TRUE(c.Covers("leg_03.csv"));
  EXPECT_FALSE(c.Covers((dir_ / "robot_mocap.csv").string()));
  EXPECT_FALSE(c.Covers("sub/robot_torso.csv.bak"));
  const std::string m = Message([&] { LoadCsvImportConfig(Write("e.yaml", "files: []\n")); });
  EXPECT_NE(m.find("files"), std::string::npos) << m;
}

TEST_F(CsvImportTest, Errors) {
  const std::string good = "t,acc_x,acc_y,acc_z,gyro_x,gyro_y,gyro_z\n0,0,0,9.8,0,0,0\n0.01,0,0,9.8,0,0,0\n";
  EXPECT_NE(Message([&] { ImportImuCsv((dir_ / "none.csv").string(), {}); }).find("not found"),
            std::string::npos);
  const std::string m1 = Message([&] {
    ImportImuCsv(Write("h.csv", "t,ax\n0,1\n"), {});
  });
  EXPECT_NE(m1.find("column 'acc_x' not found"), std::string::npos) << m1;
  const std::string m2 = Message([&] { ImportImuCsv(Write("n.csv", good + "0.02,0,zz,9.8,0,0,0\n"), {}); });
  EXPECT_NE(m2.find("line 4, column 'acc_y'"), std::string::npos) << m2;
  EXPECT_NE(m2.find("zz"), std::string::npos) << m2;
  const std::string m3 = Message([&] { ImportImuCsv(Write("d.csv", good + "0.01,0,0,9.8,0,0,0\n"), {}); });
  EXPECT_NE(m3.find("1 duplicate"), std::string::npos) << m3;
  const std::string m4 = Message([&] {
    ImportImuCsv(Write("g.csv", "t,acc_x,acc_y,acc_z,gyro_x,gyro_y,gyro_z\n0,0,0,1.0,0,0,0\n0.01,0,0,1.0,0,0,0\n"), {});
  });
  EXPECT_NE(m4.find("in g"), std::string::npos) << m4;
  const std::string m5 = Message([&] { LoadCsvImportConfig(Write("u.yaml", "time: {colum: t}\n")); });
  EXPECT_NE(m5.find("time.colum"), std::string::npos) << m5;
  const std::string m6 = Message([&] {
    LoadCsvImportConfig(Write("v.yaml", "streams:\n  - {name: a, acc_units: G}\n"));
  });
  EXPECT_NE(m6.find("acc_units"), std::string::npos) << m6;
  EXPECT_NE(m6.find("'G'"), std::string::npos) << m6;
}

TEST_F(CsvImportTest, ImportExecutableWritesARecording) {
  const std::string bin = std::string(VINS_BINARY_DIR) + "/bin/vins_import_csv";
  ASSERT_TRUE(fs::exists(bin)) << "build vins_import_csv first";
  // One file with two prefixed IMUs on one logger (hugadb-like), acc in g, sample index.
  std::string csv = "sample,thigh_acc_x,thigh_acc_y,thigh_acc_z,thigh_gyro_x,thigh_gyro_y,thigh_gyro_z,"
                    "foot_acc_x,foot_acc_y,foot_acc_z,foot_gyro_x,foot_gyro_y,foot_gyro_z\n";
  for (int i = 0; i < 300; ++i)
    csv += std::to_string(i) + ",0,0,1," + std::to_string(0.001 * i) + ",0,0,0.1,0,1.1,0,0.5,0\n";
  const std::string in = Write("two.csv", csv);
  const std::string cfg = Write("two.yaml",
                                "time: {sample_column: sample, rate_hz: 100}\n"
                                "streams:\n  - {name: thigh, prefix: thigh_, acc_units: g}\n"
                                "  - {name: foot, prefix: foot_, acc_units: g}\n");
  const std::string out = (dir_ / "rec.h5").string();
  const std::string cmd = bin + " --config " + cfg + " --torso " + in + ":thigh --foot " + in +
                          ":foot --out " + out + " --gait walk --hardware-synced > " +
                          (dir_ / "log").string() + " 2>&1";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  ASSERT_EQ(WEXITSTATUS(st), 0);
  const Recording r = ReadRecordingH5(out);
  EXPECT_EQ(r.name, "rec");
  EXPECT_TRUE(r.hardware_synced);
  EXPECT_EQ(r.torso.size(), 300);
  EXPECT_NEAR(r.torso.acc(10, 2), 9.80665, 1e-9);
  EXPECT_NEAR(r.foot.acc(10, 2), 1.1 * 9.80665, 1e-9);
  EXPECT_DOUBLE_EQ(r.foot.nominal_rate_hz, 100);
  ASSERT_EQ(r.gait_events.size(), 1u);
  EXPECT_EQ(r.gait_events[0].gait, Gait::kWalk);
  // A stream name the config lacks: exit 2, no output.
  fs::remove(out);
  const std::string bad = bin + " --config " + cfg + " --torso " + in + ":torso --foot " + in +
                          ":foot --out " + out + " > " + (dir_ / "log").string() + " 2>&1";
  const int st2 = std::system(bad.c_str());
  EXPECT_EQ(WEXITSTATUS(st2), 2);
  EXPECT_FALSE(fs::exists(out));
}

/// Every CSV under ../shared/data/real/<layout>/ with configs/import/<layout>.yaml.
TEST(CsvImportReal, ReadsEveryRealFile) {
  const fs::path real = VINS_REAL_DATA_DIR;
  if (!fs::is_directory(real)) GTEST_SKIP() << "real data folder " << real << " is absent";
  int files = 0;
  for (const auto& dir : fs::directory_iterator(real)) {
    if (!dir.is_directory()) continue;
    const std::string layout = dir.path().filename().string();
    const fs::path cfg_path = fs::path(VINS_SOURCE_DIR) / "configs" / "import" / (layout + ".yaml");
    ASSERT_TRUE(fs::exists(cfg_path)) << "no import config for " << dir.path();
    const CsvImportConfig cfg = LoadCsvImportConfig(cfg_path.string());
    int covered = 0;
    for (const auto& f : fs::directory_iterator(dir.path())) {
      if (f.path().extension() != ".csv" || !cfg.Covers(f.path().string())) continue;
      ++covered;
      SCOPED_TRACE(f.path().string());
      std::vector<ImuStream> streams;
      ASSERT_NO_THROW(streams = ImportImuCsv(f.path().string(), cfg));
      ASSERT_EQ(streams.size(), cfg.streams.size());
      for (const ImuStream& s : streams) {
        EXPECT_GT(s.size(), 1000);
        const double dur = s.t(s.size() - 1) - s.t(0);
        EXPECT_NEAR(static_cast<double>(s.size() - 1) / dur, s.nominal_rate_hz, 0.1 * s.nominal_rate_hz);
        const double med = MedianAccNorm(s);
        EXPECT_GT(med, 7.0) << s.clock;   // SI: gravity dominates
        EXPECT_LT(med, 25.0) << s.clock;
      }
      ++files;
    }
    EXPECT_GT(covered, 0) << cfg_path << " covers no file of " << dir.path();
  }
  EXPECT_GE(files, 33) << "expected 19 pyshoe + 12 hugadb + 1 go1_foot + 1 go1_trot files";
}

}  // namespace
}  // namespace vins
