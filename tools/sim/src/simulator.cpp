#include "vins/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "vins/common/errors.hpp"

namespace vins::sim {

namespace {
const Eigen::Vector3d kGravityW(0, 0, -kGravity);

Eigen::Vector3d LogMap(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.w() < 0 ? Eigen::Quaterniond(-q_in.coeffs()) : q_in;
  const double n = q.vec().norm();
  if (n < 1e-12) return 2 * q.vec();
  return 2 * std::atan2(n, q.w()) / n * q.vec();
}

std::uint64_t Mix(std::uint64_t x) {  // splitmix64
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The random streams and clocks of one recording, from its seed: independent streams per
// purpose, so that e.g. the foot noise does not change when the torso spec changes.
struct RecordingDraws {
  std::mt19937_64 rng_torso, rng_foot;
  ClockTruth c_torso, c_foot;
  RecordingDraws(const SimConfig& config, std::uint64_t seed)
      : rng_torso(Mix(seed ^ 0x7025011ULL)), rng_foot(Mix(seed ^ 0xF007ULL)) {
    std::mt19937_64 rng_clock(Mix(seed ^ 0xC10C4ULL));
    c_torso = DrawClock(config.torso_imu.clock, rng_clock);
    c_foot = DrawClock(config.foot_imu.clock, rng_clock);
  }
  /// The truth's clock maps: each sensor's, and the foot -> torso map the sync estimates.
  void SetClocks(RecordingTruth& truth) const {
    truth.torso_clock = {c_torso.offset_s, c_torso.drift_ppm};
    truth.foot_clock = {c_foot.offset_s, c_foot.drift_ppm};
    // t_torso = (1+dt) tau + ot, tau = (t_foot - of) / (1+df)  =>  t_torso = r t_foot + (ot - r of).
    const double r = (1 + c_torso.drift_ppm * 1e-6) / (1 + c_foot.drift_ppm * 1e-6);
    truth.foot_to_torso = {c_torso.offset_s - r * c_foot.offset_s, (r - 1) * 1e6};
  }
};
}  // namespace

bool SimConfig::IsValid(std::string* why) const {
  std::string w;
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!robot.IsValid(&w)) return fail("robot: " + w);
  if (!motion.IsValid(&w)) return fail("motion: " + w);
  for (int g = 0; g < kNumGaits; ++g)
    if (!gaits.gaits[g].IsValid(&w)) return fail("gaits." + GaitNames()[g] + ": " + w);
  if (!torso_imu.IsValid(&w)) return fail("imu.torso: " + w);
  if (!foot_imu.IsValid(&w)) return fail("imu.foot: " + w);
  if (!(grid_rate_hz >= 2 * std::max(torso_imu.rate_hz, foot_imu.rate_hz) && grid_rate_hz <= 20000))
    return fail("grid_rate_hz must be at least twice the IMU rates and <= 20000");
  if (!(truth_rate_hz > 0 && truth_rate_hz <= 1000)) return fail("truth_rate_hz must be in (0, 1000]");
  return true;
}

template <typename PoseFn>
IdealImuSignal IdealSignal(const PoseFn& pose, double tau0, double dt, Eigen::Index n) {
  IdealImuSignal sig;
  sig.tau0 = tau0;
  sig.dt = dt;
  sig.f_s.resize(n, 3);
  sig.omega_s.resize(n, 3);
  Pose pm = pose(tau0 - dt), p0 = pose(tau0);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Pose pp = pose(tau0 + static_cast<double>(k + 1) * dt);
    const Eigen::Vector3d a_w = (pp.p_w - 2 * p0.p_w + pm.p_w) / (dt * dt);
    const Eigen::Matrix3d R_w_s = p0.q_w.toRotationMatrix();
    sig.f_s.row(k) = (R_w_s.transpose() * (a_w - kGravityW)).transpose();
    sig.omega_s.row(k) =
        ((LogMap(p0.q_w.conjugate() * pp.q_w) - LogMap(p0.q_w.conjugate() * pm.q_w)) / (2 * dt)).transpose();
    pm = p0;
    p0 = pp;
  }
  return sig;
}

IdealImuSignal IdealTorsoSignal(const Trajectory& traj, double tau0, double dt, Eigen::Index n) {
  return IdealSignal([&](double t) { return traj.TorsoPose(t); }, tau0, dt, n);
}
IdealImuSignal IdealFootSignal(const Trajectory& traj, double tau0, double dt, Eigen::Index n) {
  return IdealSignal([&](double t) { return traj.FootPose(t); }, tau0, dt, n);
}

Trajectory BuildSessionTrajectory(const SimConfig& config, const SessionSpec& session) {
  return Trajectory::Build(session.route, config.motion, config.gaits, Mix(session.seed), config.robot);
}

Recording SimulateSession(const SimConfig& config, const SessionSpec& session,
                          SessionImuUnits* units) {
  std::string why;
  if (!config.IsValid(&why)) throw InputError("simulator config: " + why);
  const Trajectory traj = BuildSessionTrajectory(config, session);
  const double T = traj.duration();

  // Ideal signals on the grid, from 0.5 s before tau = 0 (filter settling; the robot stands).
  const double dt = 1.0 / config.grid_rate_hz;
  const double tau0 = -0.5;
  const auto n = static_cast<Eigen::Index>(std::ceil((T - tau0) / dt)) + 4;
  // One pass over the grid for both sensors (the foot pose needs the torso pose).
  std::vector<Pose> foot_poses(static_cast<size_t>(n + 2));
  const IdealImuSignal torso_sig = IdealSignal(
      [&](double t) {
        Pose pt, pf;
        traj.TorsoAndFootPose(t, pt, pf);
        const auto idx = static_cast<long>(std::lround((t - tau0) / dt)) + 1;
        foot_poses[static_cast<size_t>(std::clamp<long>(idx, 0, n + 1))] = pf;
        return pt;
      },
      tau0, dt, n);
  const IdealImuSignal foot_sig = IdealSignal(
      [&](double t) {
        const auto idx = static_cast<long>(std::lround((t - tau0) / dt)) + 1;
        return foot_poses[static_cast<size_t>(std::clamp<long>(idx, 0, n + 1))];
      },
      tau0, dt, n);

  RecordingDraws draws(config, session.seed);

  Recording rec;
  rec.name = session.name;
  rec.source = "vins_simulate seed " + std::to_string(session.seed);
  rec.hardware_synced = false;
  SessionImuUnits drawn;
  rec.torso = SimulateImu(config.torso_imu, torso_sig, draws.c_torso, 0.0, T, draws.rng_torso, "torso", nullptr,
                          &drawn.torso);
  rec.foot = SimulateImu(config.foot_imu, foot_sig, draws.c_foot, 0.0, T, draws.rng_foot, "foot", nullptr,
                         &drawn.foot);
  if (units) *units = drawn;
  for (const GaitSwitch& sw : traj.gait_switches()) rec.gait_events.push_back({draws.c_torso.ToSensor(sw.tau), sw.gait});

  RecordingTruth truth;
  const auto k = static_cast<Eigen::Index>(std::floor(T * config.truth_rate_hz)) + 1;
  truth.tau.resize(k);
  truth.p_w_torso.resize(k, 3);
  truth.q_w_torso.resize(k, 4);
  truth.p_w_foot.resize(k, 3);
  truth.q_w_foot.resize(k, 4);
  truth.foot_contact.resize(k);
  truth.gait.resize(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const double tau = static_cast<double>(i) / config.truth_rate_hz;
    Pose pt, pf;
    traj.TorsoAndFootPose(tau, pt, pf);
    truth.tau[i] = tau;
    truth.p_w_torso.row(i) = pt.p_w.transpose();
    truth.q_w_torso.row(i) << pt.q_w.w(), pt.q_w.x(), pt.q_w.y(), pt.q_w.z();
    truth.p_w_foot.row(i) = pf.p_w.transpose();
    truth.q_w_foot.row(i) << pf.q_w.w(), pf.q_w.x(), pf.q_w.y(), pf.q_w.z();
    truth.foot_contact[i] = traj.FootContact(tau) ? 1 : 0;
    truth.gait[i] = static_cast<int>(traj.GaitAt(tau));
  }
  draws.SetClocks(truth);
  rec.truth = std::move(truth);
  return rec;
}

bool ImuCalibrationMotion::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(poses >= 10 && poses <= 1000)) return fail("imu_calibration.poses must be in [10, 1000]");
  if (!(first_hold_s >= hold_s && hold_s >= 1.0)) return fail("imu_calibration: need first_hold_s >= hold_s >= 1 s");
  if (!(turn_s >= 0.5)) return fail("imu_calibration.turn_s must be >= 0.5 s");
  if (!(min_turn_deg > 0 && max_turn_deg >= min_turn_deg && max_turn_deg <= 180))
    return fail("imu_calibration: need 0 < min_turn_deg <= max_turn_deg <= 180");
  return true;
}

Recording SimulateImuCalibration(const SimConfig& config, const ImuCalibrationMotion& motion,
                                 const SessionImuUnits& units, std::uint64_t seed,
                                 const std::string& name) {
  std::string why;
  if (!config.IsValid(&why)) throw InputError("simulator config: " + why);
  if (!motion.IsValid(&why)) throw InputError(why);
  // The attitude schedule: rest k from start_k for hold_k, then a turn by Exp(axis_k angle_k).
  std::mt19937_64 rng_motion(Mix(seed ^ 0xCA11B8A7EULL));
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  struct Turn {
    double t0;
    Eigen::Quaterniond q0;
    Eigen::Vector3d axis;
    double angle;
  };
  std::vector<Turn> turns;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  double t = motion.first_hold_s;
  for (int k = 1; k < motion.poses; ++k) {
    Eigen::Vector3d axis(n01(rng_motion), n01(rng_motion), n01(rng_motion));
    axis.normalize();
    const double deg = motion.min_turn_deg + (motion.max_turn_deg - motion.min_turn_deg) * u01(rng_motion);
    turns.push_back({t, q, axis, deg * M_PI / 180.0});
    q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180.0, axis))).normalized();
    t += motion.turn_s + motion.hold_s;
  }
  const double T = t;
  const auto attitude = [&](double tau) {
    // The last turn that started at or before tau (turns are in time order).
    auto it = std::upper_bound(turns.begin(), turns.end(), tau,
                               [](double x, const Turn& tr) { return x < tr.t0; });
    if (it == turns.begin()) return Eigen::Quaterniond::Identity();
    const Turn& tr = *(it - 1);
    const double s = std::clamp((tau - tr.t0) / motion.turn_s, 0.0, 1.0);
    const double profile = s * s * (3 - 2 * s);  // smoothstep: zero rate at both ends
    return (tr.q0 * Eigen::Quaterniond(Eigen::AngleAxisd(profile * tr.angle, tr.axis))).normalized();
  };
  const double dt = 1.0 / config.grid_rate_hz;
  const double tau0 = -0.5;
  const auto n = static_cast<Eigen::Index>(std::ceil((T - tau0) / dt)) + 4;
  const IdealImuSignal sig = IdealSignal(
      [&](double tau) {
        Pose p;
        p.p_w = Eigen::Vector3d::Zero();
        p.q_w = attitude(tau);
        return p;
      },
      tau0, dt, n);
  RecordingDraws draws(config, seed);
  Recording rec;
  rec.name = name;
  rec.source = "vins_simulate imu calibration seed " + std::to_string(seed);
  rec.torso = SimulateImu(config.torso_imu, sig, draws.c_torso, 0.0, T, draws.rng_torso, "torso", &units.torso);
  rec.foot = SimulateImu(config.foot_imu, sig, draws.c_foot, 0.0, T, draws.rng_foot, "foot", &units.foot);
  rec.gait_events.push_back({draws.c_torso.ToSensor(0.0), Gait::kWalk});  // the recording format wants one
  RecordingTruth truth;
  const auto k = static_cast<Eigen::Index>(std::floor(T * config.truth_rate_hz)) + 1;
  truth.tau.resize(k);
  truth.p_w_torso = MatX3::Zero(k, 3);
  truth.p_w_foot = MatX3::Zero(k, 3);
  truth.q_w_torso.resize(k, 4);
  truth.foot_contact.assign(static_cast<std::size_t>(k), 0);
  truth.gait.assign(static_cast<std::size_t>(k), 0);
  for (Eigen::Index i = 0; i < k; ++i) {
    truth.tau[i] = static_cast<double>(i) / config.truth_rate_hz;
    const Eigen::Quaterniond qa = attitude(truth.tau[i]);
    truth.q_w_torso.row(i) << qa.w(), qa.x(), qa.y(), qa.z();
  }
  truth.q_w_foot = truth.q_w_torso;
  draws.SetClocks(truth);
  rec.truth = std::move(truth);
  return rec;
}

}  // namespace vins::sim
