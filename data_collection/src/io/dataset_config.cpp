#include <fstream>
#include <sstream>

#include "vins/common/yaml_reader.hpp"
#include "vins/data/dataset_io.hpp"

namespace vins {

std::string ApplySyncModel(const std::string& path, ClockSyncConfig& sync) {
  YamlMap m = YamlMap::LoadFile(path);
  auto read_map = [&](const char* key, std::array<double, kNumGaits>& v) {
    if (!m.Has(key)) return;
    YamlMap c = m.Child(key);
    for (int g = 0; g < kNumGaits; ++g) c.Read(GaitNames()[static_cast<std::size_t>(g)], v[static_cast<std::size_t>(g)]);
    c.Finish();
  };
  read_map("gait_latency_s", sync.gait_latency_s);
  read_map("gait_latency_per_hz_s", sync.gait_latency_per_hz_s);
  read_map("gait_latency_per_peak_s", sync.gait_latency_per_peak_s);
  read_map("gait_sign", sync.gait_sign);
  read_map("gait_weight", sync.gait_weight);
  m.Finish();
  const std::string v = sync.Validate();
  if (!v.empty()) throw InputError(path, v.substr(0, v.find(':')), v.substr(v.find(':') + 2));
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

DatasetConfig LoadDatasetConfig(const std::string& path, std::string* text) {
  YamlMap m = YamlMap::LoadFile(path);
  DatasetConfig c;
  m.Read("window", c.window);
  m.Read("stride", c.stride);
  m.Read("rate_hz", c.rate_hz);
  m.Read("max_gap_s", c.max_gap_s);
  m.Read("min_overlap_s", c.min_overlap_s);
  m.Read("labels", c.labels);
  m.Read("drop_duplicate_timestamps", c.read.drop_duplicate_timestamps);
  m.Read("check_acc_units", c.read.check_acc_units);
  YamlMap s = m.Child("sync");
  s.Read("use_acc_norm", c.sync.use_acc_norm);
  s.Read("acc_second_difference", c.sync.acc_second_difference);
  s.Read("use_gyro_norm", c.sync.use_gyro_norm);
  s.Read("grid_rate_hz", c.sync.grid_rate_hz);
  s.Read("highpass_s", c.sync.highpass_s);
  s.Read("segment_s", c.sync.segment_s);
  s.Read("hop_s", c.sync.hop_s);
  s.Read("offset_min_s", c.sync.offset_min_s);
  s.Read("offset_max_s", c.sync.offset_max_s);
  s.Read("max_drift_ppm", c.sync.max_drift_ppm);
  s.Read("refine_halfwidth_s", c.sync.refine_halfwidth_s);
  s.Read("min_peak_corr", c.sync.min_peak_corr);
  s.Read("min_segments", c.sync.min_segments);
  s.Read("skip_gait_changes", c.sync.skip_gait_changes);
  s.Read("gait_margin_s", c.sync.gait_margin_s);
  YamlMap lat = s.Child("gait_latency_s");
  YamlMap sg = s.Child("gait_sign");
  YamlMap wt = s.Child("gait_weight");
  YamlMap lhz = s.Child("gait_latency_per_hz_s");
  YamlMap lpk = s.Child("gait_latency_per_peak_s");
  for (int g = 0; g < kNumGaits; ++g) {
    lat.Read(GaitNames()[static_cast<std::size_t>(g)], c.sync.gait_latency_s[static_cast<std::size_t>(g)]);
    wt.Read(GaitNames()[static_cast<std::size_t>(g)], c.sync.gait_weight[static_cast<std::size_t>(g)]);
    sg.Read(GaitNames()[static_cast<std::size_t>(g)], c.sync.gait_sign[static_cast<std::size_t>(g)]);
    lhz.Read(GaitNames()[static_cast<std::size_t>(g)], c.sync.gait_latency_per_hz_s[static_cast<std::size_t>(g)]);
    lpk.Read(GaitNames()[static_cast<std::size_t>(g)], c.sync.gait_latency_per_peak_s[static_cast<std::size_t>(g)]);
  }
  lat.Finish();
  sg.Finish();
  wt.Finish();
  lhz.Finish();
  lpk.Finish();
  s.Finish();
  YamlMap sp = m.Child("split");
  long long seed = static_cast<long long>(c.split.seed);
  sp.Read("seed", seed);
  c.split.seed = static_cast<std::uint64_t>(seed);
  sp.Read("val_fraction", c.split.val_fraction);
  sp.Read("test_fraction", c.split.test_fraction);
  sp.Finish();
  m.Finish();
  const std::string v = c.Validate();
  if (!v.empty()) {
    const auto colon = v.find(':');
    throw InputError(path, v.substr(0, colon), v.substr(colon + 2));
  }
  if (text) {
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    *text = ss.str();
  }
  return c;
}

}  // namespace vins
