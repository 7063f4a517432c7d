// YAML form of an IMU calibration (vins_calibrate_imu writes it, vins_zupt --imu-calibration
// reads it). Matrices are row-major lists of 9 numbers.
#include <Eigen/LU>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

#include "vins/common/yaml_reader.hpp"
#include "vins/data/imu_calibration.hpp"

namespace vins {
namespace {

std::string Row9(const Eigen::Matrix3d& m) {
  std::ostringstream o;
  o << std::setprecision(10) << "[";
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) o << (i + j ? ", " : "") << m(i, j);
  o << "]";
  return o.str();
}

std::string Row3(const Eigen::Vector3d& v) {
  std::ostringstream o;
  o << std::setprecision(10) << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
  return o.str();
}

Eigen::Matrix3d ReadMatrix(YamlMap& m, const std::string& key) {
  const std::vector<double> v = m.RequireNumbers(key, 9);  // row-major 3x3
  const Eigen::Matrix3d M = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v.data());
  if (!M.allFinite()) m.Fail(key, "non-finite entry");
  if (std::abs(M.determinant() - 1) > 0.2)
    m.Fail(key, "determinant " + std::to_string(M.determinant()) + " is not near 1 (not a calibration matrix)");
  return M;
}

Eigen::Vector3d ReadVector(YamlMap& m, const std::string& key) {
  std::vector<double> v;
  return m.ReadNumbers(key, 3, v) ? Eigen::Vector3d(v[0], v[1], v[2]) : Eigen::Vector3d::Zero();
}

}  // namespace

std::string ImuCalibrationToYaml(const ImuCalibration& c, const std::string& sensor) {
  std::ostringstream o;
  o << std::setprecision(6);
  o << "# IMU calibration (vins_calibrate_imu; Tedaldi et al. ICRA 2014). Apply a <- acc_matrix a,\n"
    << "# w <- gyro_matrix w; the biases are this recording's (turn-on biases change per power-up).\n"
    << "sensor: \"" << sensor << "\"\n"
    << "acc_matrix: " << Row9(c.acc_matrix) << "\n"
    << "gyro_matrix: " << Row9(c.gyro_matrix) << "\n"
    << "acc_bias_mps2: " << Row3(c.acc_bias) << "\n"
    << "gyro_bias_first_rest_radps: " << Row3(c.gyro_bias_first_rest) << "\n"
    << "rests: " << c.rests << "\n"
    << "turns: " << c.turns << "\n"
    << "acc_rms_mps2: {before: " << c.acc_rms_before << ", after: " << c.acc_rms_after << "}\n"
    << "gyro_rms_deg: {before: " << c.gyro_rms_before_deg << ", after: " << c.gyro_rms_after_deg << "}\n";
  return o.str();
}

ImuCalibration LoadImuCalibration(const std::string& path) {
  YamlMap m = YamlMap::LoadFile(path);
  ImuCalibration c;
  std::string sensor;
  m.Read("sensor", sensor);
  c.acc_matrix = ReadMatrix(m, "acc_matrix");
  c.gyro_matrix = ReadMatrix(m, "gyro_matrix");
  c.acc_bias = ReadVector(m, "acc_bias_mps2");
  c.gyro_bias_first_rest = ReadVector(m, "gyro_bias_first_rest_radps");
  m.Read("rests", c.rests);
  m.Read("turns", c.turns);
  YamlMap a = m.Child("acc_rms_mps2");
  a.Read("before", c.acc_rms_before);
  a.Read("after", c.acc_rms_after);
  a.Finish();
  YamlMap g = m.Child("gyro_rms_deg");
  g.Read("before", c.gyro_rms_before_deg);
  g.Read("after", c.gyro_rms_after_deg);
  g.Finish();
  m.Finish();
  return c;
}

}  // namespace vins
