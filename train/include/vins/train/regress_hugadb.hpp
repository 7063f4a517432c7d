#pragma once
// HuGaDB walking recordings (../shared/data/real/hugadb_walking/, README there) as regressor
// windows: one body location's IMU (thigh) -> another's (foot), both legs, split by file
// ("-Test" files: test; configured files: validation; the rest: training). Training windows
// may overlap more (train_stride) than the evaluation windows (stride). The left leg can be
// mirrored into the right leg's frame (left_mirror), so that one mapping serves both. A sample is
// valid when neither sensor is saturated (<location>_saturated = 0); invalid samples stay in
// the windows (the model sees what the sensor gave) but count in no loss and no metric.
#include <string>
#include <vector>

#include "vins/train/regress_config.hpp"
#include "vins/train/regress_trainer.hpp"

namespace vins::train {

/// One CSV: the columns of the header, rows of numbers.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int Column(const std::string& name, const std::string& file) const;  ///< throws InputError
};
CsvTable ReadNumericCsv(const std::string& path);

struct HugadbSplits {
  RegressWindows train, val, test;   ///< left-leg windows in the mirrored frame (left_mirror)
  torch::Tensor train_left, val_left, test_left;  ///< (N) uint8, 1 = window of the left leg
  std::vector<std::string> train_files, val_files, test_files;
};

/// Windows of one file and side (n x 6 input, n x 6 output, valid flags), `stride` samples
/// apart; a left-leg window gets cfg.left_mirror's signs on both sensors.
RegressWindows HugadbFileWindows(const CsvTable& table, const std::string& file,
                                 const HugadbConfig& cfg, const std::string& side, int stride);

/// (N, W, 6) windows back in each sensor's own frame: the left-leg rows (left = 1) get the
/// mirror's signs again (a sign flip is its own inverse); unchanged without a mirror.
torch::Tensor HugadbSensorFrame(const torch::Tensor& windows, const torch::Tensor& left,
                                const HugadbConfig& cfg);

/// Reads every *.csv in `dir` (sorted), windows it and splits it.
HugadbSplits LoadHugadb(const std::string& dir, const HugadbConfig& cfg);

}  // namespace vins::train
