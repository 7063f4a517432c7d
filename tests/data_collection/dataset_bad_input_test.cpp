// The bad-input table, run through the real executable: each case must exit 2 with a
// message naming the file, the field and the value, and leave no output file behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vins/data/h5_util.hpp"
#include "vins/data/recording_io.hpp"
#include "vins/data/synthetic_recording.hpp"

namespace vins {
namespace {

namespace fs = std::filesystem;

class DatasetBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vins_badin_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "rec");
    fs::create_directories(dir_ / "out");
    config_ = (dir_ / "dataset.yaml").string();
    WriteConfig("");
  }
  void TearDown() override { fs::remove_all(dir_); }

  void WriteConfig(const std::string& extra) {
    std::ofstream(config_) << "window: 100\nstride: 100\nsync:\n  segment_s: 10\n  hop_s: 5\n"
                           << extra;
  }
  static Recording Good(const std::string& name) {
    SyntheticRecordingOptions o;
    o.name = name;
    o.duration_s = 40;
    o.segment_s = 20;
    return MakeSyntheticRecording(o);
  }
  std::string RecPath(const std::string& name) const { return (dir_ / "rec" / (name + ".h5")).string(); }

  /// Runs vins_dataset; returns the exit code and fills out_ with stdout+stderr.
  int Run(const std::string& config = "", const std::string& extra_args = "") {
    const std::string bin = std::string(VINS_BINARY_DIR) + "/bin/vins_dataset";
    const std::string log = (dir_ / "log.txt").string();
    const std::string cmd = bin + " --config " + (config.empty() ? config_ : config) +
                            " --recordings " + (dir_ / "rec").string() + " --out " +
                            (dir_ / "out" / "ds.h5").string() + " --metrics " +
                            (dir_ / "out" / "m.json").string() + " " + extra_args + " > " + log + " 2>&1";
    const int st = std::system(cmd.c_str());
    std::ifstream f(log);
    std::stringstream ss;
    ss << f.rdbuf();
    out_ = ss.str();
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  void ExpectBadInput(const std::vector<std::string>& parts, const std::string& config = "",
                      const std::string& extra_args = "") {
    ASSERT_TRUE(fs::exists(std::string(VINS_BINARY_DIR) + "/bin/vins_dataset"))
        << "build vins_dataset first";
    EXPECT_EQ(Run(config, extra_args), 2) << out_;
    for (const auto& p : parts)
      EXPECT_NE(out_.find(p), std::string::npos) << "message lacks '" << p << "':\n" << out_;
    EXPECT_TRUE(fs::is_empty(dir_ / "out")) << "output left behind";
  }
  fs::path dir_;
  std::string config_;
  std::string out_;
};

TEST_F(DatasetBadInput, GoodInputSucceeds) {
  WriteRecordingH5(Good("a"), RecPath("a"));
  WriteRecordingH5(Good("b"), RecPath("b"));
  EXPECT_EQ(Run(), 0) << out_;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "ds.h5"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "m.json"));
}

TEST_F(DatasetBadInput, MissingConfigFile) {
  WriteRecordingH5(Good("a"), RecPath("a"));
  ExpectBadInput({"nope.yaml", "not found"}, (dir_ / "nope.yaml").string());
}

TEST_F(DatasetBadInput, MissingRecordingsFolder) {
  fs::remove_all(dir_ / "rec");
  ExpectBadInput({"rec", "--recordings", "not a directory"});
}

TEST_F(DatasetBadInput, TruncatedHdf5) {
  WriteRecordingH5(Good("a"), RecPath("a"));
  fs::resize_file(RecPath("a"), fs::file_size(RecPath("a")) / 3);
  ExpectBadInput({"a.h5"});
}

TEST_F(DatasetBadInput, CorruptHdf5) {
  std::ofstream(RecPath("a")) << "\x89HDF garbage garbage garbage";
  ExpectBadInput({"a.h5", "not an HDF5 file"});
}

TEST_F(DatasetBadInput, NanSample) {
  Recording r = Good("a");
  r.foot.acc(123, 0) = std::nan("");
  WriteRecordingH5(r, RecPath("a"));
  ExpectBadInput({"a.h5", "/foot/acc", "sample 123", "nan"});
}

TEST_F(DatasetBadInput, InfSample) {
  Recording r = Good("a");
  r.torso.gyro(77, 2) = -INFINITY;
  WriteRecordingH5(r, RecPath("a"));
  ExpectBadInput({"a.h5", "/torso/gyro", "sample 77", "inf"});
}

TEST_F(DatasetBadInput, NonMonotonicTimestamps) {
  Recording r = Good("a");
  r.torso.t(500) = r.torso.t(498);
  r.torso.t(501) = r.torso.t(497);
  WriteRecordingH5(r, RecPath("a"));
  ExpectBadInput({"a.h5", "/torso/t", "2 non-monotonic", "sample 500"});
}

TEST_F(DatasetBadInput, DuplicateTimestampsReportedThenDropped) {
  Recording r = Good("a");
  for (int i : {300, 301, 900}) r.foot.t(i) = r.foot.t(i - 1);
  WriteRecordingH5(r, RecPath("a"));
  ExpectBadInput({"a.h5", "/foot/t", "3 duplicate", "300", "900", "drop_duplicate_timestamps"});
  WriteConfig("drop_duplicate_timestamps: true\n");
  EXPECT_EQ(Run(), 0) << out_;
  EXPECT_NE(out_.find("dropped"), std::string::npos) << out_;
}

TEST_F(DatasetBadInput, FootDoesNotOverlapTorso) {
  Recording r = Good("a");
  r.foot.t.array() += 1000.0;
  WriteRecordingH5(r, RecPath("a"));
  ExpectBadInput({"a.h5", "/foot/t", "does not overlap", "1000"});
}

TEST_F(DatasetBadInput, UnknownGaitName) {
  WriteRecordingH5(Good("a"), RecPath("a"));
  {
    H5::H5File f(RecPath("a"), H5F_ACC_RDWR);
    H5::Group g = f.openGroup("/gait_events");
    g.unlink("gait");
    h5::WriteStrings(g, "gait", {"walk", "trot"});
  }
  ExpectBadInput({"a.h5", "/gait_events/gait[1]", "trot"});
}

TEST_F(DatasetBadInput, UnknownGaitInLabelFile) {
  WriteRecordingH5(Good("a"), RecPath("a"));
  std::ofstream((dir_ / "rec" / "a.labels.csv").string()) << "t_start,t_end,gait\n0,20,walk\n20,40,crawl\n";
  ExpectBadInput({"a.labels.csv", "line 3", "crawl"});
}

TEST_F(DatasetBadInput, AccelerometerInG) {
  Recording r = Good("a");
  r.torso.acc /= 9.80665;
  WriteRecordingH5(r, RecPath("a"));
  ExpectBadInput({"a.h5", "/torso/acc", "in g"});
}

TEST_F(DatasetBadInput, UnknownConfigKey) {
  WriteRecordingH5(Good("a"), RecPath("a"));
  WriteConfig("windw: 300\n");
  ExpectBadInput({"dataset.yaml", "windw", "300", "unknown"});
  WriteConfig("sync:\n  ofset_max_s: 0.1\n");
  std::ofstream(config_) << "window: 100\nsync:\n  ofset_max_s: 0.1\n";
  ExpectBadInput({"dataset.yaml", "sync.ofset_max_s", "0.1"});
}

// --sync-model: a robot's sync maps in their own file replace the config's; a bad key or value
// there is named with that file.
TEST_F(DatasetBadInput, SyncModelFile) {
  WriteRecordingH5(Good("a"), RecPath("a"));
  WriteRecordingH5(Good("b"), RecPath("b"));
  const std::string model = (dir_ / "sync.yaml").string();
  std::ofstream(model) << "gait_latency_s: {walk: 0.001, run: 0.002}\ngait_sign: {walk: 1}\n";
  EXPECT_EQ(Run("", "--sync-model " + model), 0) << out_;
  ASSERT_TRUE(fs::exists(dir_ / "out" / "ds.h5"));
  fs::remove(dir_ / "out" / "ds.h5");
  fs::remove(dir_ / "out" / "m.json");
  std::ofstream(model) << "gait_latncy_s: {walk: 0.001}\n";
  ExpectBadInput({"sync.yaml", "gait_latncy_s"}, "", "--sync-model " + model);
  std::ofstream(model) << "gait_weight: {walk: -1}\n";
  ExpectBadInput({"sync.yaml", "gait_weight"}, "", "--sync-model " + model);
  ExpectBadInput({"none.yaml"}, "", "--sync-model " + (dir_ / "none.yaml").string());
}

TEST_F(DatasetBadInput, InvalidConfigValue) {
  WriteRecordingH5(Good("a"), RecPath("a"));
  std::ofstream(config_) << "window: 1\n";
  ExpectBadInput({"dataset.yaml", "window", "1"});
}

}  // namespace
}  // namespace vins
