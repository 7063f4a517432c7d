// IMU calibration (data_collection/include/vins/data/imu_calibration.hpp) against the
// simulator's calibration motion (SimulateImuCalibration): the fitted matrices must undo the
// unit's scale and cross-axis errors, and the simulated calibration must be of the same unit
// as the session it was drawn for.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "vins/common/errors.hpp"
#include "vins/data/imu_calibration.hpp"
#include "vins/sim/simulator.hpp"

namespace vins {
namespace {

sim::SessionImuUnits DatasheetLikeUnits() {
  // Scale and cross-axis errors of the size the datasheets give (0.5 %, 0.67 %), fixed here.
  sim::SessionImuUnits u;
  u.foot.gyro << 1.006, 0.007, -0.005,  //
      -0.006, 0.995, 0.008,             //
      0.004, -0.007, 1.004;
  u.foot.acc << 0.996, -0.004, 0.003,  //
      0.005, 1.005, -0.006,            //
      -0.003, 0.006, 0.997;
  u.torso = u.foot;
  return u;
}

// The largest deviation of the singular values of a matrix from 1.
double ScaleError(const Eigen::Matrix3d& m) {
  const Eigen::Matrix3d mtm = m.transpose() * m;  // singular values: sqrt of its eigenvalues
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(mtm);
  return (es.eigenvalues().array().sqrt() - 1.0).abs().maxCoeff();
}

TEST(ImuCalibration, UndoesTheUnitsScaleAndCrossAxisErrors) {
  const sim::SimConfig cfg;
  const sim::SessionImuUnits units = DatasheetLikeUnits();
  const Recording rec = sim::SimulateImuCalibration(cfg, sim::ImuCalibrationMotion{}, units, 7, "cal");
  const ImuCalibration c = CalibrateImu(rec.foot, ImuCalibrationConfig{}, "cal: /foot");
  EXPECT_EQ(c.rests, sim::ImuCalibrationMotion{}.poses);
  // The calibrated sensor: w_c = G M w, a_c = A M a (+ biases). Both products must be the same
  // rotation (the calibrated frame is the accelerometer's orthogonalized frame, a small turn
  // away from the true one): their scales within 0.05 % of 1 and their difference small.
  const Eigen::Matrix3d Pg = c.gyro_matrix * units.foot.gyro, Pa = c.acc_matrix * units.foot.acc;
  EXPECT_GT(ScaleError(units.foot.gyro), 3e-3);  // there was something to remove
  std::printf("scale errors: gyro %.2e -> %.2e, acc %.2e -> %.2e, |GM - AM| %.2e, turn rms %.4f -> %.4f deg\n",
              ScaleError(units.foot.gyro), ScaleError(Pg), ScaleError(units.foot.acc), ScaleError(Pa),
              (Pg - Pa).norm(), c.gyro_rms_before_deg, c.gyro_rms_after_deg);
  EXPECT_LT(ScaleError(Pg), 5e-4) << "G M =\n" << Pg;
  EXPECT_LT(ScaleError(Pa), 5e-4) << "A M =\n" << Pa;
  EXPECT_LT((Pg - Pa).norm(), 2e-3) << "G M - A M =\n" << Pg - Pa;
  EXPECT_LT(c.gyro_rms_after_deg, 0.2 * c.gyro_rms_before_deg);
  EXPECT_LT(c.acc_rms_after, 0.2 * c.acc_rms_before);
}

TEST(ImuCalibration, ForcedUnitsLeaveEveryOtherDrawAsItWas) {
  // SimulateImu with the units it drew forced back in gives the identical stream, so a
  // calibration session changes nothing else about the simulated data.
  sim::IdealImuSignal sig;
  sig.dt = 1e-3;
  sig.tau0 = -0.5;
  const Eigen::Index n = 3500;
  sig.f_s = MatX3::Zero(n, 3);
  sig.f_s.col(2).setConstant(9.81);
  sig.omega_s = MatX3::Zero(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) sig.omega_s(k, 0) = std::sin(0.003 * static_cast<double>(k));
  const sim::ImuSpec spec = sim::DatasheetIcm20948();
  const sim::ClockTruth clock{0.01, 20};
  std::mt19937_64 r1(5), r2(5);
  sim::ImuUnitErrors drawn;
  const ImuStream a = sim::SimulateImu(spec, sig, clock, 0.0, 2.5, r1, "foot", nullptr, &drawn);
  const ImuStream b = sim::SimulateImu(spec, sig, clock, 0.0, 2.5, r2, "foot", &drawn);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ((a.gyro - b.gyro).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((a.acc - b.acc).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((drawn.gyro - Eigen::Matrix3d::Identity()).norm(), 1e-4);  // errors were drawn
}

TEST(ImuCalibration, SessionUnitsReachTheCalibrationRecording) {
  // The calibration of a session's foot IMU, applied to the unit the session drew, removes
  // that unit's errors; applied to another unit it does not.
  sim::SimConfig cfg;
  sim::SessionSpec spec;
  spec.name = "s";
  spec.seed = 11;
  spec.route.waypoints_w = {Eigen::Vector2d(0, 0), Eigen::Vector2d(5, 0)};
  spec.route.still_start_s = 2;
  spec.route.still_end_s = 1;
  spec.route.schedule.push_back({Gait::kWalk, 5.0, 0.5, 0.0});
  sim::SessionImuUnits units;
  (void)sim::SimulateSession(cfg, spec, &units);
  const Recording cal = sim::SimulateImuCalibration(cfg, sim::ImuCalibrationMotion{}, units, 99, "cal");
  const ImuCalibration c = CalibrateImu(cal.foot, ImuCalibrationConfig{}, "cal");
  EXPECT_LT(ScaleError(c.gyro_matrix * units.foot.gyro), 5e-4);
  EXPECT_GT(ScaleError(c.gyro_matrix * DatasheetLikeUnits().foot.gyro), 2e-3);
}

TEST(ImuCalibration, BadInputIsAClearError) {
  const sim::SimConfig cfg;
  sim::ImuCalibrationMotion few;
  few.poses = 10;
  const Recording rec = sim::SimulateImuCalibration(cfg, few, DatasheetLikeUnits(), 3, "cal");
  ImuCalibrationConfig c;
  c.min_rests = 12;
  try {
    CalibrateImu(rec.foot, c, "cal.h5: /foot");
    FAIL() << "too few rests accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cal.h5: /foot"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("rests"), std::string::npos);
  }
  ImuStream in_g = rec.foot;
  in_g.acc /= 9.80665;  // data in g
  EXPECT_THROW(CalibrateImu(in_g, ImuCalibrationConfig{}, "cal"), InputError);
}

TEST(ImuCalibration, YamlRoundTripAndStrictReading) {
  ImuCalibration c;
  c.gyro_matrix << 1.001, 0.002, 0, -0.002, 0.999, 0.001, 0, 0, 1.0005;
  c.acc_matrix(1, 0) = 0.003;
  c.rests = 30;
  c.turns = 29;
  const auto dir = std::filesystem::temp_directory_path() / "vins_imu_calibration_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "cal.yaml").string();
  std::ofstream(path) << ImuCalibrationToYaml(c, "ICM-20948");
  const ImuCalibration r = LoadImuCalibration(path);
  EXPECT_LT((r.gyro_matrix - c.gyro_matrix).norm(), 1e-9);
  EXPECT_LT((r.acc_matrix - c.acc_matrix).norm(), 1e-9);
  EXPECT_EQ(r.rests, 30);
  std::ofstream(path) << ImuCalibrationToYaml(c, "x") << "gyro_scale: 1\n";
  EXPECT_THROW(LoadImuCalibration(path), InputError);  // unknown key
  std::ofstream(path) << "acc_matrix: [1, 0, 0, 0, 1, 0, 0, 0, 1]\ngyro_matrix: [1, 0, 0]\n";
  EXPECT_THROW(LoadImuCalibration(path), InputError);  // wrong shape
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vins
