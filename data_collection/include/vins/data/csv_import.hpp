#pragma once
// CSV import of IMU streams as real loggers write them (README "CSV import").
// Default layout: header t,acc_x,acc_y,acc_z,gyro_x,gyro_y,gyro_z (extra columns ignored),
// SI units. Other layouts through a YAML import config (configs/import/*.yaml): column names
// or a column prefix per stream, several streams in one file, units g or m/s^2 and deg/s or
// rad/s, timestamps in s/ms/us/ns, or a sample-index column (or the row number) plus a rate.
#include <string>
#include <vector>

#include "vins/data/imu_validation.hpp"

namespace vins {

struct CsvStreamLayout {
  std::string name = "imu";       ///< stream name used to pick it (e.g. "foot", "thigh")
  std::string sensor;             ///< sensor model, stored in the recording
  std::vector<std::string> acc = {"acc_x", "acc_y", "acc_z"};
  std::vector<std::string> gyro = {"gyro_x", "gyro_y", "gyro_z"};
  std::string acc_units = "m/s^2";  ///< "m/s^2" or "g"
  std::string gyro_units = "rad/s"; ///< "rad/s" or "deg/s"
};

struct CsvImportConfig {
  /// File-name patterns (fnmatch, no directory) of the CSV files this layout describes; a folder
  /// may hold other files (e.g. go1_trot's mocap poses beside its IMU log).
  std::vector<std::string> files = {"*.csv"};
  std::string time_column = "t";  ///< timestamps; empty: use sample_column / row number + rate
  std::string time_units = "s";   ///< s | ms | us | ns
  std::string sample_column;      ///< sample index column (used when time_column is empty)
  double rate_hz = 0;             ///< [Hz] rate for sample indices; also the nominal rate
  std::vector<CsvStreamLayout> streams = {CsvStreamLayout{}};
  RecordingReadOptions checks;    ///< drop_duplicate_timestamps, check_acc_units
  std::string Validate() const;   ///< empty if valid, else "field: problem"
  /// True if the file name (its last path component) matches one of `files`.
  bool Covers(const std::string& csv_path) const;
};

/// Parses an import config (strict YAML). An empty path gives the default layout.
CsvImportConfig LoadCsvImportConfig(const std::string& path);

/// Reads every stream of the layout from one CSV file, converted to SI and validated
/// (ValidateImuStream): InputError naming file, line/column and value.
std::vector<ImuStream> ImportImuCsv(const std::string& csv_path, const CsvImportConfig& config);

/// The stream called `name` (or the only one when name is empty); InputError otherwise.
const ImuStream& PickStream(const std::vector<ImuStream>& streams, const std::string& name,
                            const std::string& csv_path);

}  // namespace vins
