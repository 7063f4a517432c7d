#include "vins/train/regress_hugadb.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vins/common/errors.hpp"
#include "vins/common/log.hpp"

namespace vins::train {

namespace fs = std::filesystem;

int CsvTable::Column(const std::string& name, const std::string& file) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw InputError(file, name, "column is missing from the header");
  return static_cast<int>(it - columns.begin());
}

CsvTable ReadNumericCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "file", "cannot be opened");
  CsvTable t;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, "header", "file is empty");
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) {
      while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.pop_back();
      t.columns.push_back(c);
    }
  }
  int64_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    std::vector<double> row;
    row.reserve(t.columns.size());
    const char* p = line.c_str();
    while (true) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p || !std::isfinite(v))
        throw InputError(path, "line " + std::to_string(line_no),
                         "field " + std::to_string(row.size() + 1) + " is not a finite number");
      row.push_back(v);
      p = end;
      while (*p == ' ' || *p == '\r') ++p;
      if (*p == ',') {
        ++p;
        continue;
      }
      if (*p == '\0') break;
      throw InputError(path, "line " + std::to_string(line_no), "unexpected character");
    }
    if (row.size() != t.columns.size())
      throw InputError(path, "line " + std::to_string(line_no),
                       std::to_string(row.size()) + " fields, header has " +
                           std::to_string(t.columns.size()));
    t.rows.push_back(std::move(row));
  }
  return t;
}

RegressWindows HugadbFileWindows(const CsvTable& table, const std::string& file,
                                 const HugadbConfig& cfg, const std::string& side, int stride) {
  VINS_CHECK(stride >= 1, "HuGaDB windows: stride must be >= 1");
  static const char* kSuffix[6] = {"acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z"};
  int in_col[6], out_col[6];
  for (int c = 0; c < 6; ++c) {
    in_col[c] = table.Column(side + "_" + cfg.input + "_" + kSuffix[c], file);
    out_col[c] = table.Column(side + "_" + cfg.output + "_" + kSuffix[c], file);
  }
  const int in_sat = table.Column(side + "_" + cfg.input + "_saturated", file);
  const int out_sat = table.Column(side + "_" + cfg.output + "_saturated", file);
  const int64_t n = static_cast<int64_t>(table.rows.size());
  const int64_t W = cfg.window;
  const int64_t count = n >= W ? (n - W) / stride + 1 : 0;
  float sign[6] = {1, 1, 1, 1, 1, 1};
  if (side == "left" && !cfg.left_mirror.empty())
    for (int c = 0; c < 6; ++c) sign[c] = static_cast<float>(cfg.left_mirror[static_cast<size_t>(c)]);
  RegressWindows r;
  r.X = torch::empty({count, W, 6});
  r.Y = torch::empty({count, W, 6});
  r.valid = torch::empty({count, W}, torch::kUInt8);
  float* X = r.X.data_ptr<float>();
  float* Y = r.Y.data_ptr<float>();
  uint8_t* V = r.valid.data_ptr<uint8_t>();
  for (int64_t w = 0; w < count; ++w) {
    for (int64_t i = 0; i < W; ++i) {
      const auto& row = table.rows[static_cast<size_t>(w * stride + i)];
      for (int c = 0; c < 6; ++c) {
        X[(w * W + i) * 6 + c] = sign[c] * static_cast<float>(row[static_cast<size_t>(in_col[c])]);
        Y[(w * W + i) * 6 + c] = sign[c] * static_cast<float>(row[static_cast<size_t>(out_col[c])]);
      }
      V[w * W + i] = row[static_cast<size_t>(in_sat)] == 0 && row[static_cast<size_t>(out_sat)] == 0;
    }
  }
  return r;
}

torch::Tensor HugadbSensorFrame(const torch::Tensor& windows, const torch::Tensor& left,
                                const HugadbConfig& cfg) {
  if (cfg.left_mirror.empty() || !left.defined()) return windows;
  VINS_CHECK(windows.dim() == 3 && windows.size(2) == 6 && left.numel() == windows.size(0),
             "HugadbSensorFrame: windows (N, W, 6) and N side flags");
  std::vector<float> m(cfg.left_mirror.begin(), cfg.left_mirror.end());
  const torch::Tensor signs = torch::tensor(m).view({1, 1, 6});
  const torch::Tensor is_left = left.to(torch::kBool).view({-1, 1, 1});
  return torch::where(is_left, windows * signs, windows);
}

HugadbSplits LoadHugadb(const std::string& dir, const HugadbConfig& cfg) {
  if (!fs::is_directory(dir)) throw InputError(dir, "data", "is not a directory");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".csv") files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(dir, "data", "holds no .csv files");
  for (const auto& v : cfg.val_files)
    if (std::find(files.begin(), files.end(), v) == files.end())
      throw InputError(dir, "hugadb.val_files", "'" + v + "' is not in the folder");
  HugadbSplits s;
  std::vector<RegressWindows> tr, va, te;
  std::vector<torch::Tensor> tr_l, va_l, te_l;
  for (const auto& f : files) {
    const std::string path = (fs::path(dir) / f).string();
    const CsvTable table = ReadNumericCsv(path);
    const bool is_test = f.find(cfg.test_marker) != std::string::npos;
    const bool is_val = std::find(cfg.val_files.begin(), cfg.val_files.end(), f) != cfg.val_files.end();
    for (const auto& side : cfg.sides) {
      RegressWindows w = HugadbFileWindows(table, path, cfg, side,
                                           is_test || is_val ? cfg.stride : cfg.TrainStride());
      (is_test ? te_l : is_val ? va_l : tr_l)
          .push_back(torch::full({w.size()}, side == "left" ? 1 : 0, torch::kUInt8));
      (is_test ? te : is_val ? va : tr).push_back(std::move(w));
    }
    (is_test ? s.test_files : is_val ? s.val_files : s.train_files).push_back(f);
  }
  s.train = RegressWindows::Cat(tr);
  s.val = RegressWindows::Cat(va);
  s.test = RegressWindows::Cat(te);
  auto cat = [](const std::vector<torch::Tensor>& v) {
    return v.empty() ? torch::empty({0}, torch::kUInt8) : torch::cat(v, 0);
  };
  s.train_left = cat(tr_l);
  s.val_left = cat(va_l);
  s.test_left = cat(te_l);
  if (s.train.size() == 0 || s.test.size() == 0)
    throw InputError(dir, "data", "no training or no test windows (test files contain '" +
                                      cfg.test_marker + "')");
  log::Info("HuGaDB: " + std::to_string(s.train.size()) + " train, " +
            std::to_string(s.val.size()) + " val, " + std::to_string(s.test.size()) +
            " test windows");
  return s;
}

}  // namespace vins::train
