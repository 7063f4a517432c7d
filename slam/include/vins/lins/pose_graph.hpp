#pragma once
// 4-DOF pose graph for loop closure: position and yaw per keyframe; roll and pitch stay as the
// odometry estimated them. With an IMU, gravity makes roll and pitch observable, so a LiDAR-
// inertial odometry drifts in x, y, z and yaw only (the same reduction as VINS-Mono's loop
// closure, Qin et al., T-RO 2018, §VIII-B). Edge residual (frames in the names):
//   r_p   = Rz(yaw_i)^T (p_w_j - p_w_i) - dp_i     (j's position seen from i's heading frame)
//   r_yaw = wrap(yaw_j - yaw_i - dyaw)
// solved by Gauss-Newton on the sparse normal equations, node 0 fixed (the gauge).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace vins::lins {

/// Yaw of R_w_b for R = Rz(yaw) Ry(pitch) Rx(roll).
double YawOf(const Eigen::Matrix3d& R_w_b);
Eigen::Matrix3d RotZ(double yaw);
double WrapAngle(double a);  ///< into (-pi, pi]

/// Pose j seen from pose i in 4 DOF: dp_i = Rz(yaw_i)^T (p_w_j - p_w_i), dyaw = yaw_j - yaw_i.
struct YawPositionDelta {
  Eigen::Vector3d dp_i = Eigen::Vector3d::Zero();  ///< [m]
  double dyaw = 0;                                  ///< [rad]
};
YawPositionDelta RelativeYawPosition(const Eigen::Isometry3d& T_w_i, const Eigen::Isometry3d& T_w_j);

struct PoseGraphEdge {
  int i = 0, j = 0;
  YawPositionDelta z;
  Eigen::Matrix4d information = Eigen::Matrix4d::Identity();  ///< of [r_p (3), r_yaw]
};

struct PoseGraphResult {
  int iterations = 0;
  double initial_cost = 0;  ///< sum of r^T I r before
  double final_cost = 0;    ///< and after
  bool converged = false;
};

class PoseGraph4Dof {
 public:
  /// Adds a node at T_w_b; returns its index.
  int AddNode(const Eigen::Isometry3d& T_w_b);
  void AddEdge(const PoseGraphEdge& e);  ///< indices must exist, i != j
  /// Gauss-Newton over every node but node 0; stops when the step is below `tol` (m, rad).
  PoseGraphResult Optimize(int max_iterations = 10, double tol = 1e-6);
  /// Current estimate of node i: its position and yaw, with its original roll and pitch.
  Eigen::Isometry3d Pose(int i) const;
  int size() const { return static_cast<int>(nodes_.size()); }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }

  /// The edge residual at (p_i, yaw_i, p_j, yaw_j) and its Jacobians (columns [p (3), yaw]).
  static Eigen::Vector4d Residual(const Eigen::Vector3d& p_w_i, double yaw_i, const Eigen::Vector3d& p_w_j,
                                  double yaw_j, const YawPositionDelta& z, Eigen::Matrix4d* J_i,
                                  Eigen::Matrix4d* J_j);

 private:
  struct Node {
    Eigen::Vector3d p_w;
    double yaw;
    Eigen::Matrix3d R_tilt;  ///< R_w_b = Rz(yaw) R_tilt
  };
  double Cost() const;
  std::vector<Node> nodes_;
  std::vector<PoseGraphEdge> edges_;
};

}  // namespace vins::lins
