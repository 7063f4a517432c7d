// Fusion of VINS into LINS (slam/include/vins/fusion): the switch with hysteresis, the
// degenerate subspace, and the stride-velocity constraint (Jacobian, projection, causality).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "vins/fusion/fusion_switch.hpp"
#include "vins/fusion/vins_fusion.hpp"
#include "vins/fusion/vins_velocity_constraint.hpp"

namespace vins::fusion {
namespace {

// A corridor along world x: F F^T small along x, large along y and z.
lins::DegeneracyResult CorridorDegeneracy(const Eigen::Vector3d& axis_w) {
  lins::DegeneracyResult d;
  Eigen::Vector3d a = axis_w.normalized(), b = Eigen::Vector3d::UnitZ().cross(a).normalized();
  d.eig_F << 0.5, 800, 1200;
  d.U_F.col(0) = a;
  d.U_F.col(1) = b;
  d.U_F.col(2) = a.cross(b);
  d.degenerate = d.degenerate_eq2 = true;
  d.dir_w = a;
  return d;
}

lins::DegeneracyResult RichDegeneracy() {
  lins::DegeneracyResult d;
  d.eig_F << 500, 800, 1200;
  d.U_F.setIdentity();
  d.degenerate = false;
  return d;
}

TEST(FusionSwitch, OnOnlyWhenTravellingAlongTheDegenerateDirectionWithHysteresis) {
  SwitchConfig cfg;
  cfg.on_scans = 2;
  cfg.off_scans = 3;
  ASSERT_EQ(cfg.Validate(), "");
  FusionSwitch sw(cfg);
  const auto corridor = CorridorDegeneracy(Eigen::Vector3d::UnitX());
  // Walking across the degenerate axis (along y): no trigger.
  EXPECT_FALSE(sw.Update(corridor, 1, Eigen::Vector3d(0, 1.0, 0)));
  EXPECT_EQ(sw.last_trigger(), Trigger::kNone);
  // Walking along it: on after two scans.
  EXPECT_FALSE(sw.Update(corridor, 1, Eigen::Vector3d(1.0, 0.1, 0)));
  EXPECT_TRUE(sw.Update(corridor, 1, Eigen::Vector3d(1.0, 0.1, 0)));
  EXPECT_EQ(sw.last_trigger(), Trigger::kTravelAlongDegenerate);
  // Two good scans are not enough to switch off, three are.
  EXPECT_TRUE(sw.Update(RichDegeneracy(), 0, Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(sw.Update(RichDegeneracy(), 0, Eigen::Vector3d(1, 0, 0)));
  EXPECT_FALSE(sw.Update(RichDegeneracy(), 0, Eigen::Vector3d(1, 0, 0)));
  EXPECT_EQ(sw.switches(), 2);
}

TEST(FusionSwitch, LowInformationAndMultiDirectionTrigger) {
  SwitchConfig cfg;
  cfg.on_scans = 1;
  cfg.min_information = 10.0;
  FusionSwitch sw(cfg);
  auto weak = RichDegeneracy();
  weak.eig_F[0] = 5.0;
  EXPECT_TRUE(sw.Update(weak, 0, Eigen::Vector3d(0, 1, 0)));
  EXPECT_EQ(sw.last_trigger(), Trigger::kLowInformation);
  cfg.min_information = 0.0;
  FusionSwitch sw2(cfg);
  auto court = CorridorDegeneracy(Eigen::Vector3d::UnitX());
  EXPECT_TRUE(sw2.Update(court, 2, Eigen::Vector3d(0, 1, 0)));
  EXPECT_EQ(sw2.last_trigger(), Trigger::kMultiDirection);
}

TEST(DegenerateSubspace, SelectsTheWeakEigenvectors) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 0).normalized();
  Eigen::Matrix3Xd U = DegenerateSubspace(CorridorDegeneracy(axis), 0.05);
  ASSERT_EQ(U.cols(), 1);
  EXPECT_NEAR(std::abs(U.col(0).dot(axis)), 1.0, 1e-12);
  EXPECT_EQ(DegenerateSubspace(RichDegeneracy(), 0.05).cols(), 0);
  auto court = RichDegeneracy();
  court.eig_F << 1, 2, 1000;
  EXPECT_EQ(DegenerateSubspace(court, 0.05).cols(), 2);
}

TEST(DegenerateSubspace, LeavesDirectionsWithEnoughLidarInformationToTheLidar) {
  // A partly degenerate place: lambda_0 = 60 is below 0.15 lambda_max (180) but well observed
  // in absolute terms; lambda_1 = 150 likewise. With max_information 83 only lambda_0 < 83
  // is VINS's; with 50 neither is, and then the flagged dir_w is not added either.
  auto place = RichDegeneracy();
  place.eig_F << 60, 150, 1200;
  place.degenerate = place.degenerate_eq2 = true;
  place.dir_w = place.U_F.col(0);
  EXPECT_EQ(DegenerateSubspace(place, 0.15).cols(), 2);
  const Eigen::Matrix3Xd U = DegenerateSubspace(place, 0.15, 83.0);
  ASSERT_EQ(U.cols(), 1);
  EXPECT_NEAR(std::abs(U.col(0).dot(place.U_F.col(0))), 1.0, 1e-12);
  EXPECT_EQ(DegenerateSubspace(place, 0.15, 50.0).cols(), 0);
  // A corridor (lambda_0 = 0.5) stays VINS's at any sensible cap.
  EXPECT_EQ(DegenerateSubspace(CorridorDegeneracy(Eigen::Vector3d::UnitX()), 0.15, 83.0).cols(), 1);
}

TEST(FusionSwitch, DoesNotTriggerWithoutADirectionForVins) {
  // Flagged degenerate (eq. 2) and travelling along dir_w, but no direction passed the
  // information cap (0 dims): LINS runs alone, the virtual IMU stays off.
  SwitchConfig cfg;
  cfg.on_scans = 1;
  FusionSwitch sw(cfg);
  const auto corridor = CorridorDegeneracy(Eigen::Vector3d::UnitX());
  EXPECT_FALSE(sw.Update(corridor, 0, Eigen::Vector3d(1, 0, 0)));
  EXPECT_EQ(sw.last_trigger(), Trigger::kNone);
  EXPECT_TRUE(sw.Update(corridor, 1, Eigen::Vector3d(1, 0, 0)));
}

TEST(VelocityConstraintConfig, NegativeInformationCapIsRejected) {
  VelocityConstraintConfig c;
  c.max_lidar_information = -1;
  EXPECT_NE(c.Validate().find("max_lidar_information"), std::string::npos);
}

std::vector<ins::StrideResult> Strides(double speed, double stride_s, int n) {
  std::vector<ins::StrideResult> s;
  for (int i = 0; i < n; ++i) {
    ins::StrideResult r;
    r.t_begin = i * stride_s;
    r.t_end = (i + 1) * stride_s;
    r.duration_s = stride_s;
    // The VINS frame's yaw is arbitrary: the displacement points anywhere horizontally.
    r.displacement_w = Eigen::Vector3d(0.6, -0.8, 0.05) * speed * stride_s;
    s.push_back(r);
  }
  return s;
}

TEST(FusionConfig, VirtualImuScheduleIsValidated) {
  FusionConfig c;
  ASSERT_EQ(c.Validate(), "");
  c.virtual_imu.horizon_s = 0;
  EXPECT_NE(c.Validate().find("virtual_imu.horizon_s"), std::string::npos);
  c = FusionConfig{};
  c.virtual_imu.warmup_s = -1;
  EXPECT_NE(c.Validate().find("virtual_imu.warmup_s"), std::string::npos);
}

TEST(StrideVelocityTrack, IsCausalAndAgesOut) {
  StrideVelocityTrack track(Strides(1.0, 0.5, 10));
  double s = 0, vz = 0;
  EXPECT_FALSE(track.Query(0.4, 2.0, 3.0, s, vz));  // no stride has ended yet
  ASSERT_TRUE(track.Query(0.6, 2.0, 3.0, s, vz));
  EXPECT_NEAR(s, 1.0, 1e-12);
  EXPECT_NEAR(vz, 0.05, 1e-12);
  EXPECT_FALSE(track.Query(5.0 + 2.5, 2.0, 3.0, s, vz));  // last stride ended 2.5 s before
}

TEST(StrideVelocityTrack, ReplaceFromSwapsOnlyTheRecomputedSegment) {
  // On demand: a stretch from t = 2.2 s recomputed with more data replaces the strides that
  // end in it, keeps the earlier ones, and the track stays ordered by end time.
  StrideVelocityTrack track(Strides(1.0, 0.5, 8));  // strides end at 0.5 ... 4.0 s
  std::vector<ins::StrideResult> seg = Strides(2.0, 0.5, 7);
  for (auto& r : seg) { r.t_begin += 2.5; r.t_end += 2.5; }  // 2.5-3.0 ... 5.5-6.0 s at 2 m/s
  track.ReplaceFrom(2.2, seg);
  EXPECT_EQ(track.size(), 4u + 7u);  // 0.5 ... 2.0 kept; 2.5 ... 4.0 (ending after 2.2) replaced
  double s = 0, vz = 0;
  ASSERT_TRUE(track.Query(2.4, 2.0, 3.0, s, vz));
  EXPECT_NEAR(s, 1.0, 1e-12);  // before the stretch: the old strides
  ASSERT_TRUE(track.Query(3.1, 2.0, 3.0, s, vz));
  EXPECT_NEAR(s, 2.0, 1e-12);  // inside: the recomputed ones only
  ASSERT_TRUE(track.Query(6.0, 2.0, 3.0, s, vz));
  EXPECT_NEAR(s, 2.0, 1e-12);
}

// n strides, each reported by the detector as consecutive pieces {duration [s], distance [m]}
// along `axis_w`.
std::vector<ins::StrideResult> SplitStrides(int n, const std::vector<std::pair<double, double>>& pieces,
                                            const Eigen::Vector3d& axis_w) {
  std::vector<ins::StrideResult> v;
  double t = 0;
  for (int i = 0; i < n; ++i) {
    for (const auto& [dur, dist] : pieces) {
      ins::StrideResult r;
      r.t_begin = t;
      t += dur;
      r.t_end = t;
      r.duration_s = dur;
      r.displacement_w = dist * axis_w;
      v.push_back(r);
    }
  }
  return v;
}

TEST(StrideVelocityTrack, WindowAveragesDistanceOverTimeNotPerStrideSpeeds) {
  // A detector that splits every stride into a slow long piece and a fast short piece.
  StrideVelocityTrack track(SplitStrides(10, {{0.45, 0.30}, {0.15, 0.30}}, Eigen::Vector3d::UnitX()));
  double s = 0, vz = 0;
  ASSERT_TRUE(track.Query(4.8, 2.0, 3.0, s, vz, 1.2));
  EXPECT_NEAR(s, 0.6 / 0.6, 1e-9);  // 0.6 m per 0.6 s, whatever the split
}

TEST(StrideVelocityTrack, MergesAStanceTheDetectorSplit) {
  // The virtual foot's detector pattern (seed-1 campus): a split stance gives a 0.35 s "stride"
  // of 0.02 m, then a swing-only one of 0.16 s carrying the rest, 0.40 m. True speed 0.42/0.51.
  const std::vector<ins::StrideResult> v =
      SplitStrides(12, {{0.35, 0.02}, {0.16, 0.40}}, Eigen::Vector3d::UnitY());
  const double truth = 0.42 / 0.51;
  // A window that starts between a stance half and its swing half (0.94 s: stride 2's halves
  // end at 0.86 and 1.02 s) holds that swing alone: 0.40 m in 0.16 s on top of 4 whole strides.
  const double t_q = 6 * 0.51 + 0.01, window = t_q - (2 * 0.51 - 0.08);
  StrideVelocityTrack split(v);
  double s = 0, vz = 0;
  ASSERT_TRUE(split.Query(t_q, 2.0, 3.0, s, vz, window));
  EXPECT_GT(s, 1.1 * truth) << "unmerged, the window's edge cuts a stride in two";
  StrideVelocityTrack merged(v);
  merged.MergeSplitStrides(0.1, 3.0);
  EXPECT_EQ(merged.size(), 12u);
  EXPECT_NEAR(merged.strides().front().duration_s, 0.51, 1e-12);
  EXPECT_NEAR(merged.strides().front().t_begin, 0.0, 1e-12);
  ASSERT_TRUE(merged.Query(t_q, 2.0, 3.0, s, vz, window));
  EXPECT_NEAR(s, truth, 1e-9);
  // Strides put in later (on demand) are merged too, and a lone short tail waits for its swing.
  StrideVelocityTrack od(std::vector<ins::StrideResult>(v.begin(), v.begin() + 21));
  od.MergeSplitStrides(0.1, 3.0);
  EXPECT_EQ(od.size(), 11u);  // 10 merged, the 21st (a stance half) alone
  od.ReplaceFrom(v[20].t_begin, std::vector<ins::StrideResult>(v.begin() + 20, v.end()));
  EXPECT_EQ(od.size(), 12u);
}

TEST(VinsVelocityConstraint, ActsOnlyAlongTheDegenerateDirectionWithACorrectJacobian) {
  StrideVelocityTrack track(Strides(1.2, 0.5, 20));
  VelocityConstraintConfig cfg;
  ASSERT_EQ(cfg.Validate(), "");
  VinsVelocityConstraint c(cfg, &track);
  lins::NavState x;
  x.t = 3.0;
  x.R_w_b = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  x.v_w = Eigen::Vector3d(0.5, 0.4, 0.0);
  const Eigen::Vector3d axis = x.R_w_b.col(0);  // corridor along the body's heading
  const auto d = CorridorDegeneracy(axis);
  lins::LinearizedMeasurement m;
  c.BeginScan(false);
  EXPECT_FALSE(c.Linearize(x, d, m)) << "inactive switch: no constraint";
  c.BeginScan(true);
  ASSERT_TRUE(c.Linearize(x, d, m));
  ASSERT_EQ(m.r.size(), 1);
  // Residual: along-axis velocity minus the stride speed (sign convention h(x) - z).
  EXPECT_NEAR(m.r[0], axis.dot(x.v_w) - 1.2, 1e-9);
  // Velocity along the axis, and attitude through the LINS heading h_w; nothing else.
  Eigen::RowVectorXd H = m.H.row(0);
  EXPECT_NEAR((H.segment<3>(lins::kIdxVel).transpose() - axis).norm(), 0, 1e-12);
  EXPECT_NEAR(H.segment<3>(lins::kIdxPos).norm() + H.tail<lins::kStateDim - 9>().norm(), 0.0, 1e-12);
  // Numerical Jacobian over the whole 18-d error state.
  for (int k = 0; k < lins::kStateDim; ++k) {
    lins::StateVec dx = lins::StateVec::Zero();
    dx[k] = 1e-6;
    lins::LinearizedMeasurement mp;
    c.Linearize(x.BoxPlus(dx), d, mp);
    const double num = (mp.r[0] - m.r[0]) / 1e-6;
    // The corridor axis is held fixed here, so the attitude derivative is that of -u^T (s h_w).
    EXPECT_NEAR(num, H[k], 1e-5) << "state " << k;
  }
}

TEST(VinsFusion, SwitchesOnOnlyBelowTheActivationCapAndKeepsTheConstraintCapOnceOn) {
  // activation.max_lidar_information 20, constraint's 83: a weak direction with lambda 50 is
  // flagged (eq. 2) and walked along, but the LiDAR still holds it, so VINS stays off; at
  // lambda 10 it switches on, and once on, a scan at lambda 50 keeps it on and gets its row.
  FusionConfig cfg;
  cfg.activation.on_scans = 2;
  cfg.activation.off_scans = 3;
  cfg.activation.max_lidar_information = 20;
  cfg.constraint.max_lidar_information = 83;
  cfg.constraint.subspace_ratio = 0.15;
  ASSERT_EQ(cfg.Validate(), "");
  VinsFusion f(cfg, StrideVelocityTrack(Strides(1.0, 0.5, 40)));
  lins::NavState x;
  x.R_w_b.setIdentity();
  x.v_w = Eigen::Vector3d(1.0, 0, 0);
  auto place = [](double lambda) {
    auto d = CorridorDegeneracy(Eigen::Vector3d::UnitX());
    d.eig_F[0] = lambda;
    return d;
  };
  lins::LinearizedMeasurement m;
  double t = 5.0;
  for (int i = 0; i < 5; ++i, t += 0.1) {
    x.t = t;
    EXPECT_FALSE(f.Linearize(x, place(50), m)) << "scan " << i;
    EXPECT_FALSE(f.log().back().active);
  }
  x.t = t;
  EXPECT_FALSE(f.Linearize(x, place(10), m));  // the first trigger: on_scans 2
  t += 0.1;
  x.t = t;
  EXPECT_TRUE(f.Linearize(x, place(10), m));
  EXPECT_TRUE(f.log().back().active);
  t += 0.1;
  x.t = t;
  EXPECT_TRUE(f.Linearize(x, place(50), m)) << "once on, the constraint's cap (83) decides the rows";
  EXPECT_EQ(f.log().back().rows, 1);
  // ... and whether it stays on: more than off_scans (3) scans at lambda 50 keep it on (in a
  // corridor with VINS off, the LiDAR's wrong matches raise lambda and would keep it off).
  for (int i = 0; i < 5; ++i) {
    t += 0.1;
    x.t = t;
    EXPECT_TRUE(f.Linearize(x, place(50), m)) << "scan " << i;
    EXPECT_NE(f.log().back().trigger, Trigger::kNone);
  }
  // Above the constraint's cap the LiDAR holds it: off after off_scans.
  for (int i = 0; i < 3; ++i) {
    t += 0.1;
    x.t = t;
    f.Linearize(x, place(100), m);
  }
  EXPECT_FALSE(f.log().back().active);
}

TEST(SwitchConfig, NegativeActivationCapIsRejected) {
  SwitchConfig c;
  c.max_lidar_information = -1;
  EXPECT_NE(c.Validate().find("activation.max_lidar_information"), std::string::npos);
}

TEST(VinsVelocityConstraint, AnInformationUpdateFixesTheDegenerateVelocityOnly) {
  // Prior: velocity poorly known along x (degenerate), well known along y.
  StrideVelocityTrack track(Strides(1.0, 0.5, 20));
  VinsVelocityConstraint c(VelocityConstraintConfig{}, &track);
  c.BeginScan(true);
  lins::NavState x;
  x.t = 4.0;
  x.v_w = Eigen::Vector3d(1.6, 0.02, 0);  // drifted along x by 0.6 m/s
  lins::LinearizedMeasurement m;
  ASSERT_TRUE(c.Linearize(x, CorridorDegeneracy(Eigen::Vector3d::UnitX()), m));
  Eigen::Matrix3d P_v = Eigen::Vector3d(1.0, 1e-4, 1e-4).asDiagonal();
  Eigen::MatrixXd Hv = m.H.block(0, lins::kIdxVel, m.H.rows(), 3);
  Eigen::MatrixXd S = Hv * P_v * Hv.transpose() + m.R;
  Eigen::MatrixXd K = P_v * Hv.transpose() * S.inverse();
  Eigen::Vector3d v_post = x.v_w - K * m.r;
  EXPECT_NEAR(v_post.x(), 1.0, 0.01);
  EXPECT_NEAR(v_post.y(), 0.02, 1e-9);
}

TEST(VinsVelocityConstraint, HuberWeightSoftensOnlyOutlyingStrides) {
  StrideVelocityTrack track(Strides(1.0, 0.5, 20));
  VelocityConstraintConfig cfg;
  cfg.huber_k = 3.0;
  VinsVelocityConstraint c(cfg, &track);
  c.BeginScan(true);
  const double var = cfg.sigma_abs_mps * cfg.sigma_abs_mps + (cfg.sigma_rel * 1.0) * (cfg.sigma_rel * 1.0);
  const double gate = cfg.huber_k * std::sqrt(var);
  lins::NavState x;
  x.t = 4.0;
  lins::LinearizedMeasurement m;
  x.v_w = Eigen::Vector3d(1.0 + 0.5 * gate, 0, 0);  // inlier: plain variance
  ASSERT_TRUE(c.Linearize(x, CorridorDegeneracy(Eigen::Vector3d::UnitX()), m));
  EXPECT_NEAR(m.R(0, 0), var, 1e-12);
  x.v_w = Eigen::Vector3d(1.0 + 4.0 * gate, 0, 0);  // outlier: variance * |r| / gate
  ASSERT_TRUE(c.Linearize(x, CorridorDegeneracy(Eigen::Vector3d::UnitX()), m));
  EXPECT_NEAR(m.R(0, 0), var * 4.0, 1e-9);
  cfg.huber_k = 0;  // off: plain variance for any residual
  VinsVelocityConstraint off(cfg, &track);
  off.BeginScan(true);
  ASSERT_TRUE(off.Linearize(x, CorridorDegeneracy(Eigen::Vector3d::UnitX()), m));
  EXPECT_NEAR(m.R(0, 0), var, 1e-12);
}

TEST(VinsVelocityConstraint, AttitudeJacobianOfTheLinsHeadingMatchesNumericalDifferences) {
  // A tilted body whose heading is 0.25 rad off the corridor axis: the residual depends on the
  // attitude through h_w, and H's attitude block must match central differences.
  StrideVelocityTrack track(Strides(1.1, 0.5, 20));
  VelocityConstraintConfig cfg;
  cfg.heading_jacobian = true;
  VinsVelocityConstraint c(cfg, &track);
  c.BeginScan(true);
  lins::NavState x;
  x.t = 3.0;
  x.R_w_b = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitX())).toRotationMatrix();
  x.v_w = Eigen::Vector3d(0.7, 0.5, 0.05);
  const auto d = CorridorDegeneracy(Eigen::Vector3d(std::cos(0.15), std::sin(0.15), 0.0));
  lins::LinearizedMeasurement m;
  ASSERT_TRUE(c.Linearize(x, d, m));
  const Eigen::RowVector3d H_rot = m.H.block<1, 3>(0, lins::kIdxRot);
  EXPECT_GT(H_rot.norm(), 0.1) << "heading off the axis: the attitude must matter";
  for (int k = 0; k < 3; ++k) {
    lins::StateVec dx = lins::StateVec::Zero();
    dx[lins::kIdxRot + k] = 1e-6;
    lins::LinearizedMeasurement mp, mm;
    c.Linearize(x.BoxPlus(dx), d, mp);
    c.Linearize(x.BoxPlus(-dx), d, mm);
    EXPECT_NEAR((mp.r[0] - mm.r[0]) / 2e-6, H_rot[k], 1e-6) << "attitude " << k;
  }
  cfg.heading_jacobian = false;  // heading taken as given: velocity rows only
  VinsVelocityConstraint given(cfg, &track);
  given.BeginScan(true);
  ASSERT_TRUE(given.Linearize(x, d, m));
  EXPECT_EQ((m.H.block<1, 3>(0, lins::kIdxRot).norm()), 0.0);
}

}  // namespace
}  // namespace vins::fusion
