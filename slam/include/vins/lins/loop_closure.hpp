#pragma once
// Loop closure for LINS (LeGO-LOAM's, which LINS inherits: Shan & Englot, IROS 2018, §III-E):
// every keyframe is kept (pose, body-frame features and map points). When a new keyframe comes
// back within `search_radius_m` of a keyframe at least `min_age_s` older, its planar features
// are registered (point-to-plane ICP, eq. 4's plane residual) against the old keyframes around
// that one. An accepted registration -- small residual, enough inliers, and translation
// information that is not degenerate (a corridor revisited cannot fix the along-axis position) --
// becomes an edge of a 4-DOF pose graph (pose_graph.hpp) whose other edges are the odometry
// between consecutive keyframes; the graph is optimized and every keyframe moves.
//
// Frames: T_w_b (torso in the odometry's world frame). A keyframe remembers the pose the
// odometry had when it was added (`T_w_b_added`); any pose the odometry produced after that
// keyframe and before the next lives in the same frame, so its final pose is
//   T_final = T_w_b(kf) * T_w_b_added(kf)^-1 * T_online.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "vins/lins/pose_graph.hpp"

namespace vins::lins {

struct LoopClosureConfig {
  bool enabled = false;
  double search_radius_m = 10.0;  ///< [m] candidates this close to the new keyframe (3D, estimate)
  double min_age_s = 60.0;        ///< [s] ... and at least this much older
  double cooldown_s = 10.0;       ///< [s] no new search this soon after an accepted closure
  int submap_keyframes = 10;      ///< target map: the candidate and this many keyframes either side ...
  double submap_voxel_m = 0.3;    ///< [m] ... their planar features, voxel-downsampled
  int icp_iterations = 25;
  double icp_max_distance_m = 1.0;   ///< [m] farther nearest neighbours are no correspondence
  double plane_fit_max_m = 0.10;     ///< [m] the 5 neighbours must lie this close to their plane
  double inlier_m = 0.15;            ///< [m] |point-to-plane| counted as an inlier after ICP
  double max_rms_m = 0.08;           ///< [m] accept: inlier RMS at most this ...
  double min_inlier_fraction = 0.6;  ///< ... at least this share of the source points inliers ...
  int min_inliers = 150;
  double min_eig_ratio = 0.05;       ///< ... and lambda_min / lambda_max of the translation information above this
  /// Uniqueness probe: the registration is repeated from probe_m either side of its result along
  /// its weakest direction and must return within max_probe_disagreement_m (0: no probe).
  double probe_m = 0.5;                  ///< [m]
  double max_probe_disagreement_m = 0.05;  ///< [m]
  double max_correction_m = 5.0;     ///< [m] a registration moving the keyframe more is rejected
  double max_correction_deg = 15.0;  ///< [deg]
  /// Odometry edge noise grows with the distance between the keyframes (random walk):
  /// sigma^2 = s^2 * max(d, 0.1 m) / 1 m.
  double odom_sigma_pos_m = 0.02;    ///< [m/sqrt(m)]
  double odom_sigma_yaw_deg = 0.05;  ///< [deg/sqrt(m)]
  /// Odometry steps taken while the LiDAR was degenerate (`degenerate_noise` below; an IMU-only
  /// scan counts in every direction): their noise along those directions is this fraction of
  /// the step length. The IMU/VINS error there is a
  /// bias (a few % of the distance), not white noise: spread as white noise over a 30-keyframe
  /// stretch, a 5 % bias is 0.05 * sqrt(30) ~ 0.3 of each step. 0: like any other step.
  double degenerate_sigma_rel = 0.3;
  /// Which directions count as degenerate for that noise: "flagged" (eq. 2's flag, lambda below
  /// eq2_ratio_threshold * lambda_max) or "remapped" (those along which the update dropped the
  /// LiDAR's information: solution remapping, and the directions VINS held). A flagged direction
  /// the LiDAR still held keeps the ordinary noise.
  std::string degenerate_noise = "remapped";
  /// How that error grows along a stretch of such steps: "white" (each step independent, the
  /// variance (degenerate_sigma_rel * step)^2, so a stretch of length L gets ~ 0.09 * step * L) or
  /// "bias" (the IMU's or VINS's error there is a bias: the stretch's error is
  /// degenerate_bias_rel * L, so its variance (degenerate_bias_rel * L)^2 is spread over its steps
  /// as (2 l + s) s degenerate_bias_rel^2, l the dropped distance before the step, s the step's;
  /// a step the LiDAR held throughout ends the stretch). See DegenerateStepCovariance.
  std::string degenerate_error = "white";
  double degenerate_bias_rel = 0.05;
  double loop_sigma_pos_m = 0.05;    ///< [m] loop edge
  double loop_sigma_yaw_deg = 0.2;   ///< [deg]
  std::string Validate() const;      ///< "" or "loop_closure.<key>: why"
};

/// The extra covariance (world frame) of an odometry step of length `step_m` along the directions
/// the LiDAR did not hold during it: `D_mean` is the mean over the step's scans of their
/// projectors onto those directions (eigenvalues in [0, 1]; zero: held throughout). `run_m`
/// (bias model) is the dropped distance of the stretch so far; it is updated (reset to 0 by a
/// step the LiDAR held throughout).
Eigen::Matrix3d DegenerateStepCovariance(const LoopClosureConfig& cfg, const Eigen::Matrix3d& D_mean, double step_m,
                                         double& run_m);

/// One accepted (or, for the log, rejected) closure.
struct LoopEvent {
  double t = 0;              ///< [s] time of the new keyframe
  int keyframe = 0;          ///< the new keyframe
  int matched = 0;           ///< the old keyframe it was registered against
  bool accepted = false;
  std::string reason;        ///< why it was rejected ("" when accepted)
  int source_points = 0, inliers = 0;
  double rms_m = 0;
  double eig_ratio = 0;      ///< lambda_min / lambda_max of the translation information
  double probe_disagreement_m = 0;  ///< [m] farthest probe result from the registration
  Eigen::Vector3d shift_m = Eigen::Vector3d::Zero();  ///< registration - odometry, position [m]
  double shift_yaw_deg = 0;  ///< and yaw [deg]
  Eigen::Vector3d correction_m = Eigen::Vector3d::Zero();  ///< the newest keyframe's move after optimizing
  double correction_yaw_deg = 0;
};

class LoopClosure {
 public:
  explicit LoopClosure(const LoopClosureConfig& cfg);
  ~LoopClosure();
  LoopClosure(const LoopClosure&) = delete;
  LoopClosure& operator=(const LoopClosure&) = delete;

  /// Adds a keyframe at the odometry pose T_w_b with its features and map points (body frame);
  /// searches for a loop. Returns true when one was accepted: then every keyframe moved and
  /// `*correction` (if given) is T_new * T_old^-1 of this keyframe -- apply it to the odometry.
  /// `step_cov_w` (optional, world frame): extra noise of the odometry step from the previous
  /// keyframe -- along directions where the LiDAR was degenerate the step is only as good as the
  /// IMU or VINS that carried it, and the graph should put a loop's correction there rather
  /// than spread it evenly (LinsOdometry passes (degenerate_sigma_rel * step)^2 times the mean
  /// projector onto the degenerate directions).
  bool AddKeyframe(double t, const Eigen::Isometry3d& T_w_b, std::vector<Eigen::Vector3f> edge_b,
                   std::vector<Eigen::Vector3f> planar_b, std::vector<Eigen::Vector3f> map_b,
                   Eigen::Isometry3d* correction = nullptr,
                   const Eigen::Matrix3d& step_cov_w = Eigen::Matrix3d::Zero());

  /// The final pose of a pose the odometry produced online at time t (see the header comment).
  Eigen::Isometry3d Correct(double t, const Eigen::Isometry3d& T_online) const;

  struct Keyframe {
    double t = 0;
    Eigen::Isometry3d T_w_b = Eigen::Isometry3d::Identity();        ///< current estimate
    Eigen::Isometry3d T_w_b_added = Eigen::Isometry3d::Identity();  ///< the odometry's frame for it
    std::vector<Eigen::Vector3f> edge_b, planar_b;
    std::vector<Eigen::Vector3f> map_b;  ///< only without a spill file (see MapPoints)
    std::uint64_t map_offset = 0;        ///< in the spill file [points]
    std::uint32_t map_count = 0;
  };
  const std::vector<Keyframe>& keyframes() const { return kfs_; }
  /// Keyframe i's map points (body frame). They wait in an unlinked temporary file, so memory
  /// holds only poses and features (~25 kB per keyframe), not the ~0.4 MB of map points.
  std::vector<Eigen::Vector3f> MapPoints(int i) const;
  const std::vector<LoopEvent>& events() const { return events_; }  ///< every registration tried
  int closures() const { return closures_; }

 private:
  bool TryClose(int k, LoopEvent& ev, Eigen::Isometry3d& T_w_k_reg) const;
  LoopClosureConfig cfg_;
  std::vector<Keyframe> kfs_;
  std::FILE* spill_ = nullptr;  ///< std::tmpfile(): gone with the process; null: points stay in memory
  std::uint64_t spill_points_ = 0;
  PoseGraph4Dof graph_;
  std::vector<LoopEvent> events_;
  int closures_ = 0;
  double last_closure_t_ = -1e300;
};

}  // namespace vins::lins
