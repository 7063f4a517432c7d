#include "vins/data/csv_import.hpp"

#include <fnmatch.h>

#include <cmath>
#include <filesystem>

#include "vins/common/errors.hpp"
#include "vins/common/yaml_reader.hpp"
#include "vins/data/csv_table.hpp"

namespace vins {
namespace {

constexpr double kG = 9.80665;        // standard gravity [m/s^2] per g
constexpr double kDeg = 3.14159265358979323846 / 180.0;

double TimeScale(const std::string& u) {
  if (u == "s") return 1;
  if (u == "ms") return 1e-3;
  if (u == "us") return 1e-6;
  if (u == "ns") return 1e-9;
  return 0;
}

}  // namespace

std::string CsvImportConfig::Validate() const {
  if (TimeScale(time_units) == 0) return "time.units: must be s, ms, us or ns, is '" + time_units + "'";
  if (time_column.empty() && !(rate_hz > 0))
    return "time.rate_hz: needed (> 0) when there is no time column";
  if (!(rate_hz >= 0)) return "time.rate_hz: must be >= 0";
  if (files.empty()) return "files: at least one file-name pattern";
  if (streams.empty()) return "streams: at least one stream";
  for (const auto& s : streams) {
    if (s.acc.size() != 3) return "streams." + s.name + ".acc: needs 3 column names";
    if (s.gyro.size() != 3) return "streams." + s.name + ".gyro: needs 3 column names";
    if (s.acc_units != "m/s^2" && s.acc_units != "g")
      return "streams." + s.name + ".acc_units: must be m/s^2 or g, is '" + s.acc_units + "'";
    if (s.gyro_units != "rad/s" && s.gyro_units != "deg/s")
      return "streams." + s.name + ".gyro_units: must be rad/s or deg/s, is '" + s.gyro_units + "'";
  }
  return "";
}

bool CsvImportConfig::Covers(const std::string& csv_path) const {
  const std::string name = std::filesystem::path(csv_path).filename().string();
  for (const std::string& pattern : files)
    if (fnmatch(pattern.c_str(), name.c_str(), 0) == 0) return true;
  return false;
}

CsvImportConfig LoadCsvImportConfig(const std::string& path) {
  CsvImportConfig c;
  if (path.empty()) return c;
  YamlMap m = YamlMap::LoadFile(path);
  m.Read("files", c.files);
  YamlMap t = m.Child("time");
  t.Read("column", c.time_column);
  t.Read("units", c.time_units);
  if (t.Read("sample_column", c.sample_column) && !t.Has("column")) c.time_column.clear();
  t.Read("rate_hz", c.rate_hz);
  t.Finish();
  if (m.Has("streams")) {
    c.streams.clear();
    for (YamlMap& s : m.ChildList("streams")) {
      CsvStreamLayout l;
      s.Require("name", l.name);
      s.Read("sensor", l.sensor);
      std::string prefix;
      if (s.Read("prefix", prefix)) {
        l.acc = {prefix + "acc_x", prefix + "acc_y", prefix + "acc_z"};
        l.gyro = {prefix + "gyro_x", prefix + "gyro_y", prefix + "gyro_z"};
      }
      s.Read("acc", l.acc);
      s.Read("gyro", l.gyro);
      s.Read("acc_units", l.acc_units);
      s.Read("gyro_units", l.gyro_units);
      s.Finish();
      c.streams.push_back(l);
    }
  }
  m.Read("drop_duplicate_timestamps", c.checks.drop_duplicate_timestamps);
  m.Read("check_acc_units", c.checks.check_acc_units);
  m.Finish();
  const std::string v = c.Validate();
  if (!v.empty()) {
    const auto colon = v.find(':');
    throw InputError(path, v.substr(0, colon), v.substr(colon + 2));
  }
  return c;
}

std::vector<ImuStream> ImportImuCsv(const std::string& csv_path, const CsvImportConfig& cfg) {
  const std::string v = cfg.Validate();
  if (!v.empty()) throw InputError(csv_path, "import config", v);
  const CsvTable tab = ReadCsvTable(csv_path);
  const auto n = static_cast<Eigen::Index>(tab.rows.size());
  Eigen::VectorXd t(n);
  if (!cfg.time_column.empty()) {
    const std::size_t c = tab.Column(cfg.time_column);
    const double s = TimeScale(cfg.time_units);
    for (Eigen::Index i = 0; i < n; ++i) t(i) = s * tab.Number(static_cast<std::size_t>(i), c);
  } else if (!cfg.sample_column.empty()) {
    const std::size_t c = tab.Column(cfg.sample_column);
    for (Eigen::Index i = 0; i < n; ++i) t(i) = tab.Number(static_cast<std::size_t>(i), c) / cfg.rate_hz;
  } else {
    for (Eigen::Index i = 0; i < n; ++i) t(i) = static_cast<double>(i) / cfg.rate_hz;
  }
  std::vector<ImuStream> out;
  for (const CsvStreamLayout& l : cfg.streams) {
    ImuStream s;
    s.sensor = l.sensor;
    s.clock = l.name;
    s.Resize(n);
    s.t = t;
    std::size_t ca[3], cg[3];
    for (int k = 0; k < 3; ++k) {
      ca[k] = tab.Column(l.acc[static_cast<std::size_t>(k)]);
      cg[k] = tab.Column(l.gyro[static_cast<std::size_t>(k)]);
    }
    const double sa = l.acc_units == "g" ? kG : 1.0;
    const double sg = l.gyro_units == "deg/s" ? kDeg : 1.0;
    for (Eigen::Index i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        s.acc(i, k) = sa * tab.Number(static_cast<std::size_t>(i), ca[k]);
        s.gyro(i, k) = sg * tab.Number(static_cast<std::size_t>(i), cg[k]);
      }
    if (cfg.rate_hz > 0) {
      s.nominal_rate_hz = cfg.rate_hz;
    } else if (n >= 2) {  // median interval
      std::vector<double> dt(static_cast<std::size_t>(n - 1));
      for (Eigen::Index i = 1; i < n; ++i) dt[static_cast<std::size_t>(i - 1)] = t(i) - t(i - 1);
      std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
      const double med = dt[dt.size() / 2];
      s.nominal_rate_hz = med > 0 ? std::round(1.0 / med * 10) / 10 : 0;
    }
    ValidateImuStream(s, csv_path + ": " + l.name, cfg.checks);
    out.push_back(std::move(s));
  }
  return out;
}

const ImuStream& PickStream(const std::vector<ImuStream>& streams, const std::string& name,
                            const std::string& csv_path) {
  if (name.empty()) {
    if (streams.size() == 1) return streams[0];
    throw InputError(csv_path, "stream", "the import config defines " +
                                             std::to_string(streams.size()) +
                                             " streams: name one (FILE:STREAM)");
  }
  std::string known;
  for (const auto& s : streams) {
    if (s.clock == name) return s;
    known += (known.empty() ? "" : ", ") + s.clock;
  }
  throw InputError(csv_path, "stream", "no stream '" + name + "' in the import config (has: " + known + ")");
}

}  // namespace vins
