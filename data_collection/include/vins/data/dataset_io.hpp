#pragma once
// The gait dataset file (README "Gait dataset file"), the dataset YAML config, label files
// (CSV t_start,t_end,gait) and the build metrics JSON. Writes are atomic.
#include <string>
#include <vector>

#include "vins/data/dataset_builder.hpp"

namespace vins {

/// Parses configs/dataset.yaml (strict: unknown keys are errors). Returns the config and
/// fills `text` with the file's contents (stored in the dataset for provenance).
DatasetConfig LoadDatasetConfig(const std::string& path, std::string* text = nullptr);

/// The per-gait maps of the signal-based clock sync (gait_latency_s, gait_latency_per_hz_s,
/// gait_latency_per_peak_s, gait_sign, gait_weight; as vins_sync_calibrate writes them) from
/// their own YAML file, over `sync`: one robot's calibration beside one dataset config
/// (configs/sync/). Strict keys; InputError naming the file, key and value. Returns the text.
std::string ApplySyncModel(const std::string& path, ClockSyncConfig& sync);

/// Label file: header t_start,t_end,gait; one segment per row, torso clock [s].
std::vector<GaitSegment> ReadLabelFileCsv(const std::string& path);

void WriteGaitDatasetH5(const GaitDataset& ds, const std::string& path);

/// Reads a dataset written by WriteGaitDatasetH5 (for training and tests); validates shapes.
GaitDataset ReadGaitDatasetH5(const std::string& path);

/// M.json: per recording name, split, offset_s, drift_ppm, true_offset_s, true_drift_ppm
/// (null where unknown), windows per gait; totals per split and gait.
std::string DatasetMetricsJson(const GaitDataset& ds);

}  // namespace vins
