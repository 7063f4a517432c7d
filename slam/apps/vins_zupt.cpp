// vins_zupt: foot-IMU strapdown INS with gait-adaptive zero-velocity updates (issue 5).
//   vins_zupt --input FOOT.csv|RECORDING.h5 --config configs/vins.yaml --out TRAJ.tum
//             [--truth-columns gt_x,gt_y,gt_z] [--zv-column zv_vicon] [--metrics M.json]
// Writes one TUM line (t x y z qx qy qz qw, world frame z up) per input sample, stamped with
// the input's own time. With a truth, the metrics hold the PyShoe-protocol error
// (slam/include/vins/ins/pyshoe_protocol.hpp) and the end error over distance.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "vins/common/atomic_file.hpp"
#include "vins/common/cli.hpp"
#include "vins/common/cli_parse.hpp"
#include "vins/common/errors.hpp"
#include "vins/common/log.hpp"
#include "vins/common/yaml_reader.hpp"
#include "vins/data/csv_table.hpp"
#include "vins/data/imu_calibration.hpp"
#include "vins/data/recording_io.hpp"
#include "vins/runtime/virtual_foot.hpp"
#include "vins/ins/pyshoe_protocol.hpp"
#include "vins/ins/torso_heading.hpp"
#include "vins/ins/vins_config.hpp"
#include "vins/ins/zupt_navigator.hpp"

namespace {

using vins::InputError;
using vins::MatX3;

/// How a foot-IMU CSV is laid out (config section `input.csv`).
struct CsvInputConfig {
  std::string time_column = "t";       ///< [s]; empty: use index_column / rate_hz
  std::string index_column = "sample"; ///< sample counter when there is no time column
  std::vector<std::string> acc_columns{"acc_x", "acc_y", "acc_z"};
  std::vector<std::string> gyro_columns{"gyro_x", "gyro_y", "gyro_z"};
  std::string acc_unit = "m/s^2";      ///< m/s^2 | g
  std::string gyro_unit = "rad/s";     ///< rad/s | deg/s
};

CsvInputConfig ParseCsvInput(vins::YamlMap& root) {
  CsvInputConfig c;
  vins::YamlMap in = root.Child("input");
  vins::YamlMap csv = in.Child("csv");
  csv.Read("time_column", c.time_column);
  csv.Read("index_column", c.index_column);
  csv.Read("acc_columns", c.acc_columns);
  csv.Read("gyro_columns", c.gyro_columns);
  csv.Read("acc_unit", c.acc_unit);
  csv.Read("gyro_unit", c.gyro_unit);
  csv.Finish();
  in.Finish();
  if (c.acc_columns.size() != 3) csv.Fail("acc_columns", "needs 3 names");
  if (c.gyro_columns.size() != 3) csv.Fail("gyro_columns", "needs 3 names");
  if (c.acc_unit != "m/s^2" && c.acc_unit != "g") csv.Fail("acc_unit", "m/s^2 or g, got " + c.acc_unit);
  if (c.gyro_unit != "rad/s" && c.gyro_unit != "deg/s")
    csv.Fail("gyro_unit", "rad/s or deg/s, got " + c.gyro_unit);
  return c;
}

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) if (!item.empty()) out.push_back(item);
  return out;
}

struct Input {
  vins::ImuStream foot;
  std::vector<vins::Gait> gait;             ///< per sample, or empty
  MatX3 truth;                              ///< per sample, or 0 rows
  int truth_lag = 0;
  std::vector<std::uint8_t> reference_zv;   ///< per sample, or empty
  vins::ImuStream torso;                    ///< the recording's torso IMU (.h5 input), for --heading torso
};

Input ReadCsvInput(const std::string& path, const CsvInputConfig& c, double rate_hz,
                   const std::string& truth_columns, const std::string& zv_column,
                   const std::string& contact_column, double contact_threshold) {
  const vins::CsvTable table = vins::ReadCsvTable(path);
  Input in;
  const auto n = static_cast<Eigen::Index>(table.rows.size());
  in.foot.Resize(n);
  in.foot.sensor = "csv";
  in.foot.clock = "foot";
  in.foot.nominal_rate_hz = rate_hz;
  const bool has_t = !c.time_column.empty() && table.Has(c.time_column);
  const size_t ct = has_t ? table.Column(c.time_column) : table.Column(c.index_column);
  size_t ca[3], cg[3];
  for (int j = 0; j < 3; ++j) {
    ca[j] = table.Column(c.acc_columns[static_cast<size_t>(j)]);
    cg[j] = table.Column(c.gyro_columns[static_cast<size_t>(j)]);
  }
  const double acc_scale = c.acc_unit == "g" ? 9.80665 : 1.0;
  const double gyro_scale = c.gyro_unit == "deg/s" ? M_PI / 180.0 : 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto r = static_cast<size_t>(i);
    in.foot.t[i] = has_t ? table.Number(r, ct) : table.Number(r, ct) / rate_hz;
    for (int j = 0; j < 3; ++j) {
      in.foot.acc(i, j) = acc_scale * table.Number(r, ca[j]);
      in.foot.gyro(i, j) = gyro_scale * table.Number(r, cg[j]);
    }
  }
  if (!truth_columns.empty()) {
    const auto names = SplitCommas(truth_columns);
    if (names.size() != 3) throw InputError(path, "--truth-columns", "needs 3 names, got '" + truth_columns + "'");
    in.truth.resize(n, 3);
    for (int j = 0; j < 3; ++j) {
      const size_t col = table.Column(names[static_cast<size_t>(j)]);
      for (Eigen::Index i = 0; i < n; ++i) in.truth(i, j) = table.Number(static_cast<size_t>(i), col);
    }
  }
  if (!zv_column.empty() || !contact_column.empty()) {
    const size_t col = table.Column(zv_column.empty() ? contact_column : zv_column);
    const double thr = zv_column.empty() ? contact_threshold : 0.5;
    in.reference_zv.resize(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i)
      in.reference_zv[static_cast<size_t>(i)] = table.Number(static_cast<size_t>(i), col) > thr ? 1 : 0;
  }
  return in;
}

/// `virtual_models`: when set, the foot IMU is synthesized from the torso IMU by the exports in
/// that folder (gait from the classifier), on the torso clock; the recorded foot is not used.
Input ReadH5Input(const std::string& path, const std::string& virtual_models = "") {
  vins::Recording rec = vins::ReadRecordingH5(path);
  Input in;
  in.foot = rec.foot;
  in.torso = rec.torso;
  vins::ClockMap truth_clock;  // tau -> clock of in.foot (for the truth below)
  if (rec.truth) truth_clock = rec.truth->foot_clock;
  if (!virtual_models.empty()) {
    vins::runtime::VirtualFootStream vf = vins::runtime::SynthesizeVirtualFoot(rec, virtual_models, {});
    in.foot = std::move(vf.foot);
    in.gait = std::move(vf.gait);
    if (rec.truth) truth_clock = rec.truth->torso_clock;
  } else if (!rec.gait_events.empty()) {
    // Events are on the torso clock; map the foot times onto it.
    Eigen::VectorXd t_torso = in.foot.t;
    if (!rec.hardware_synced && rec.truth) {
      for (Eigen::Index i = 0; i < t_torso.size(); ++i)
        t_torso[i] = rec.truth->foot_to_torso.ToTorso(in.foot.t[i]);
    }
    std::vector<double> et;
    std::vector<vins::Gait> eg;
    for (const auto& e : rec.gait_events) { et.push_back(e.t); eg.push_back(e.gait); }
    in.gait = vins::ins::GaitPerSample(t_torso, et, eg);
  }
  if (rec.truth && rec.truth->tau.size() > 1) {
    const auto& tr = *rec.truth;
    const auto n = in.foot.size();
    in.truth.resize(n, 3);
    in.reference_zv.resize(static_cast<size_t>(n));
    const double a = 1.0 + truth_clock.drift_ppm * 1e-6;
    Eigen::Index j = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double tau = (in.foot.t[i] - truth_clock.offset_s) / a;
      while (j + 2 < tr.tau.size() && tr.tau[j + 1] < tau) ++j;
      const double u = std::clamp((tau - tr.tau[j]) / (tr.tau[j + 1] - tr.tau[j]), 0.0, 1.0);
      in.truth.row(i) = (1 - u) * tr.p_w_foot.row(j) + u * tr.p_w_foot.row(j + 1);
      if (!tr.foot_contact.empty())
        in.reference_zv[static_cast<size_t>(i)] = tr.foot_contact[static_cast<size_t>(u < 0.5 ? j : j + 1)];
    }
    if (tr.foot_contact.empty()) in.reference_zv.clear();
  }
  return in;
}

void WriteTum(const std::string& path, const vins::ins::ZuptResult& r) {
  std::ostringstream o;
  o << std::fixed;
  for (const auto& s : r.samples) {
    o << std::setprecision(9) << s.t << std::setprecision(6) << ' ' << s.p_w.x() << ' ' << s.p_w.y()
      << ' ' << s.p_w.z() << ' ' << std::setprecision(9) << s.q_w_b.x() << ' ' << s.q_w_b.y() << ' '
      << s.q_w_b.z() << ' ' << s.q_w_b.w() << '\n';
  }
  vins::WriteTextFileAtomic(path, o.str());
}

}  // namespace

int main(int argc, char** argv) {
  return vins::RunMain("vins_zupt", [&]() -> int {
    CLI::App app{"Foot-IMU strapdown INS with gait-adaptive zero-velocity updates (VINS)"};
    std::string input, config_path = "configs/vins.yaml", out, metrics, strides_path;
    std::string truth_columns, zv_column, contact_column, gait_name;
    double contact_threshold = 0;
    bool truth_left_handed = false, detect_only = false;
    int truth_lag = -1;
    app.add_option("--input", input, "foot IMU: CSV (layout in the config's input.csv) or recording .h5")->required();
    app.add_option("--config", config_path, "VINS config (YAML)");
    app.add_option("--out", out, "trajectory output, TUM (t x y z qx qy qz qw), one line per input sample")->required();
    app.add_option("--metrics", metrics, "metrics JSON output");
    app.add_option("--strides", strides_path, "per-stride CSV output");
    app.add_option("--truth-columns", truth_columns, "CSV columns of the truth position, e.g. gt_x,gt_y,gt_z");
    app.add_option("--truth-lag", truth_lag, "compare estimate k with truth k-lag (default: 1 for CSV, 0 for .h5)");
    app.add_flag("--truth-left-handed", truth_left_handed, "truth frame is left-handed (y mirrored), as the PyShoe Vicon CSVs");
    app.add_option("--zv-column", zv_column, "CSV column of reference zero-velocity labels (1 = still)");
    app.add_option("--contact-column", contact_column, "CSV column of a contact signal (e.g. force_z_raw)");
    app.add_option("--contact-threshold", contact_threshold, "contact where the contact column exceeds this");
    app.add_flag("--detect-only", detect_only, "only detect stance (no alignment or navigation): --out gets CSV t,statistic,threshold,stance");
    app.add_option("--gait", gait_name, "gait label for the whole input (walk, run, uphill, downhill)");
    std::string heading;
    app.add_option("--heading", heading, "heading source: foot (the filter's own yaw) or torso (the recording's "
                   "torso IMU supplies the heading changes between stances; .h5 input; README \"VINS\"); "
                   "default: the config's heading_source")
        ->check(CLI::IsMember({"foot", "torso"}));
    bool virtual_imu = false;
    std::string models_dir;
    app.add_flag("--virtual-imu", virtual_imu, "synthesize the foot IMU from the recording's torso IMU (needs --models; .h5 input)");
    app.add_option("--models", models_dir, "folder with gait_classifier.pt and models.yaml (for --virtual-imu)");
    std::string foot_calibration, torso_calibration;
    app.add_option("--imu-calibration", foot_calibration,
                   "foot IMU calibration YAML of vins_calibrate_imu: acc and gyro matrices applied to the foot IMU");
    app.add_option("--torso-imu-calibration", torso_calibration,
                   "the same for the recording's torso IMU (used by --heading torso)");
    VINS_PARSE_CLI(app, argc, argv);

    vins::YamlMap root = vins::YamlMap::LoadFile(config_path);
    const vins::ins::NavigatorConfig cfg = vins::ins::ParseNavigatorConfig(root);
    const CsvInputConfig csv_cfg = ParseCsvInput(root);
    root.Finish();
    const bool heading_from_config = heading.empty();
    if (heading_from_config) heading = cfg.heading_source;  // both checked: CLI11 IsMember, NavigatorConfig::IsValid

    const bool is_h5 = input.size() > 3 && (input.substr(input.size() - 3) == ".h5" ||
                                            input.substr(input.size() - 5) == ".hdf5");
    if (virtual_imu && !foot_calibration.empty())
      throw vins::InputError("--imu-calibration", foot_calibration,
                             "the virtual foot IMU is not a physical sensor: calibrate the torso IMU instead");
    if (virtual_imu && (!is_h5 || models_dir.empty()))
      throw vins::InputError("--virtual-imu", "", "needs a recording .h5 as --input and --models DIR");
    Input in = is_h5 ? ReadH5Input(input, virtual_imu ? models_dir : "")
                     : ReadCsvInput(input, csv_cfg, cfg.rate_hz, truth_columns, zv_column,
                                    contact_column, contact_threshold);
    if (!foot_calibration.empty()) {
      in.foot = vins::ApplyImuCalibration(in.foot, vins::LoadImuCalibration(foot_calibration));
    }
    if (!torso_calibration.empty()) {
      if (in.torso.empty())
        throw vins::InputError("--torso-imu-calibration", torso_calibration, "the input has no torso IMU");
      in.torso = vins::ApplyImuCalibration(in.torso, vins::LoadImuCalibration(torso_calibration));
    }
    in.truth_lag = truth_lag >= 0 ? truth_lag : (is_h5 ? 0 : 1);
    if (!gait_name.empty()) in.gait.assign(static_cast<size_t>(in.foot.size()), vins::ParseGait(gait_name, "--gait"));

    if (detect_only) {
      const double rate = vins::ins::CheckSampleRate(in.foot.t, cfg.rate_hz, cfg.rate_tolerance, input);
      const auto d = vins::ins::DetectStance(in.foot, in.gait, cfg.detector, cfg.rate_hz, input);
      std::ostringstream o;
      o << "t,statistic,threshold,stance\n" << std::setprecision(9);
      long stance = 0;
      for (Eigen::Index i = 0; i < in.foot.size(); ++i) {
        const auto k = static_cast<size_t>(i);
        o << in.foot.t[i] << ',' << d.statistic[i] << ',' << d.threshold[i] << ',' << int(d.stance[k]) << '\n';
        stance += d.stance[k];
      }
      vins::WriteTextFileAtomic(out, o.str());
      nlohmann::json m = {{"input", input}, {"config", config_path}, {"samples", in.foot.size()},
                          {"median_rate_hz", rate},
                          {"stance_fraction", double(stance) / double(std::max<Eigen::Index>(1, in.foot.size()))}};
      if (!in.reference_zv.empty()) {
        const auto s = vins::ins::ScoreDetection(d.stance, in.reference_zv);
        long ref = 0;
        for (auto v : in.reference_zv) ref += v;
        m["detection"] = {{"precision", s.precision}, {"recall", s.recall}, {"f1", s.f1}, {"accuracy", s.accuracy},
                          {"reference_fraction", double(ref) / double(in.reference_zv.size())},
                          {"reference", zv_column.empty() ? contact_column + " > " + std::to_string(contact_threshold) : zv_column}};
      }
      if (!metrics.empty()) vins::WriteTextFileAtomic(metrics, m.dump(1) + "\n");
      vins::log::Info("vins_zupt: detect-only, " + std::to_string(in.foot.size()) + " samples" +
                      (m.contains("detection") ? ", F1 " + std::to_string(m["detection"]["f1"].get<double>()) : ""));
      return 0;
    }
    if (heading == "torso" && in.torso.empty())
      throw vins::InputError(heading_from_config ? config_path + ": heading_source" : std::string("--heading"), heading,
                             "needs a recording .h5 with a torso IMU as --input" +
                                 std::string(heading_from_config ? " (or --heading foot)" : ""));
    vins::ins::ZuptResult r = vins::ins::RunZuptNavigator(in.foot, in.gait, cfg, input);
    double heading_correction = 0;
    if (heading == "torso") {
      // Foot and torso clocks are taken as one here (tens of ms apart in a recording): the
      // error this makes at a turn is removed at the next stances (torso_heading.hpp).
      const vins::ins::YawTrack yaw = vins::ins::TorsoYawTrack(in.torso, cfg.alignment, in.torso.nominal_rate_hz > 0 ? in.torso.nominal_rate_hz : cfg.rate_hz, input);
      heading_correction = vins::ins::ApplyHeadingTrack(r, yaw, cfg.heading_axis_b);
    }
    WriteTum(out, r);

    nlohmann::json m;
    m["input"] = input;
    m["config"] = config_path;
    m["samples"] = in.foot.size();
    m["median_rate_hz"] = r.median_rate_hz;
    m["g_used_mps2"] = r.g_used_mps2;
    m["alignment"] = {{"begin", r.alignment.begin}, {"end", r.alignment.end},
                      {"sensor_z_up", r.alignment.z_axis_up}, {"g_measured_mps2", r.alignment.g_measured_mps2}};
    long stance = 0;
    for (auto s : r.detection.stance) stance += s;
    m["stance_fraction"] = double(stance) / double(std::max<Eigen::Index>(1, in.foot.size()));
    m["zupt_updates"] = r.zupt_updates;
    m["strides"] = r.strides.size();
    m["heading"] = heading;
    if (!foot_calibration.empty()) m["imu_calibration"] = foot_calibration;
    if (!torso_calibration.empty()) m["torso_imu_calibration"] = torso_calibration;
    if (heading == "torso") m["heading_correction_end_deg"] = heading_correction * 180.0 / M_PI;
    if (cfg.gap_bridge_s > 0) m["gaps"] = {{"bridged", r.gaps_bridged}, {"relevelled", r.gap_relevels}};
    double est_dist = 0;
    for (size_t i = 1; i < r.samples.size(); ++i) est_dist += (r.samples[i].p_w - r.samples[i - 1].p_w).head<2>().norm();
    m["estimate_distance_m"] = est_dist;
    if (in.truth.rows() == in.foot.size() && in.truth.rows() > in.truth_lag + 2) {
      MatX3 est(in.foot.size(), 3);
      for (Eigen::Index i = 0; i < est.rows(); ++i) est.row(i) = r.samples[static_cast<size_t>(i)].p_w.transpose();
      vins::ins::ProtocolOptions po;
      po.truth_lag = in.truth_lag;
      po.mirror_truth_y = truth_left_handed;
      const auto e = vins::ins::EvaluatePyShoeProtocol(est, in.truth, po);
      m["mean_error_2d_m"] = e.mean_error_2d_m;
      m["distance_m"] = e.distance_m;
      m["end_error_m"] = e.end_error_2d_m;
      m["end_error_pct"] = e.distance_m > 0 ? 100.0 * e.end_error_2d_m / e.distance_m : 0.0;
      m["protocol"] = {{"truth_lag", po.truth_lag}, {"align_index", e.align_index},
                       {"heading_rad", e.heading_rad}, {"truth_left_handed", truth_left_handed}};
    }
    if (!in.reference_zv.empty()) {
      const auto s = vins::ins::ScoreDetection(r.detection.stance, in.reference_zv);
      m["detection"] = {{"precision", s.precision}, {"recall", s.recall}, {"f1", s.f1},
                        {"accuracy", s.accuracy}, {"reference", zv_column.empty() ? (contact_column.empty() ? "truth foot_contact" : contact_column) : zv_column}};
    }
    if (!strides_path.empty()) {
      std::ostringstream o;
      o << "t_begin,t_end,duration_s,dx_m,dy_m,dz_m,heading_change_rad\n" << std::setprecision(9);
      for (const auto& s : r.strides)
        o << s.t_begin << ',' << s.t_end << ',' << s.duration_s << ',' << s.displacement_w.x() << ','
          << s.displacement_w.y() << ',' << s.displacement_w.z() << ',' << s.heading_change_rad << '\n';
      vins::WriteTextFileAtomic(strides_path, o.str());
    }
    if (!metrics.empty()) vins::WriteTextFileAtomic(metrics, m.dump(1) + "\n");
    vins::log::Info("vins_zupt: " + std::to_string(in.foot.size()) + " samples, " +
                    std::to_string(r.strides.size()) + " strides" +
                    (m.contains("mean_error_2d_m") ? ", mean 2D error " + std::to_string(m["mean_error_2d_m"].get<double>()) + " m" : ""));
    return 0;
  });
}
