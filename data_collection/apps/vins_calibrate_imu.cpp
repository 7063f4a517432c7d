// vins_calibrate_imu: scale factors, non-orthogonality and misalignment of an IMU (accelerometer
// and gyroscope) from a recording of the sensor resting in many orientations and turned between
// them (README "IMU calibration"; Tedaldi et al., ICRA 2014). Writes the YAML that
// `vins_zupt --imu-calibration` applies.
#include <cstdio>

#include "vins/common/atomic_file.hpp"
#include "vins/common/cli.hpp"
#include "vins/common/cli_parse.hpp"
#include "vins/common/errors.hpp"
#include "vins/common/log.hpp"
#include "vins/data/imu_calibration.hpp"
#include "vins/data/recording_io.hpp"

int main(int argc, char** argv) {
  return vins::RunMain("vins_calibrate_imu", [&]() -> int {
    CLI::App app{"IMU calibration from rests in many orientations (Tedaldi et al. 2014): writes "
                 "acc_matrix and gyro_matrix for vins_zupt --imu-calibration"};
    std::string input, sensor = "foot", out;
    vins::ImuCalibrationConfig cfg;
    app.add_option("--input", input, "recording .h5 of the calibration motion")->required();
    app.add_option("--sensor", sensor, "which stream of the recording: foot or torso")
        ->check(CLI::IsMember({"foot", "torso"}));
    app.add_option("--out", out, "calibration YAML to write")->required();
    app.add_option("--rest-max-rate", cfg.rest_max_rate, "[rad/s] rest detection threshold");
    app.add_option("--min-rest", cfg.min_rest_s, "[s] shortest rest");
    app.add_option("--gravity", cfg.gravity_mps2, "[m/s^2] local gravity");
    VINS_PARSE_CLI(app, argc, argv);
    const vins::Recording rec = vins::ReadRecordingH5(input);
    const vins::ImuStream& s = sensor == "foot" ? rec.foot : rec.torso;
    const vins::ImuCalibration c = vins::CalibrateImu(s, cfg, input + ": /" + sensor);
    vins::WriteTextFileAtomic(out, vins::ImuCalibrationToYaml(c, s.sensor));
    char line[512];
    std::snprintf(line, sizeof line,
                  "vins_calibrate_imu: %d rests, %d turns; |a| - g rms %.4f -> %.4f m/s^2, gravity "
                  "direction per turn rms %.3f -> %.3f deg; wrote %s",
                  c.rests, c.turns, c.acc_rms_before, c.acc_rms_after, c.gyro_rms_before_deg,
                  c.gyro_rms_after_deg, out.c_str());
    vins::log::Info(line);
    return 0;
  });
}
