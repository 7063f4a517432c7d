#pragma once
// The local map: the feature points (world frame) of the most recent keyframes, voxel-
// downsampled, with a KD-tree (nanoflann) for nearest-neighbour search. Rebuilt when a keyframe
// enters, so its size (and memory) is bounded by the keyframe window. The KD-tree type stays
// in the source file (pimpl), keeping nanoflann out of this header.
#include <Eigen/Core>
#include <deque>
#include <memory>
#include <vector>

namespace vins::lins {

/// Voxel downsampling: the first point of each voxel of size `voxel_m`, in input order.
std::vector<Eigen::Vector3d> VoxelDownsample(const std::vector<Eigen::Vector3d>& pts, double voxel_m);

/// One point cloud with a KD-tree over it.
class KdCloud {
 public:
  KdCloud();
  ~KdCloud();
  KdCloud(KdCloud&&) noexcept;
  KdCloud& operator=(KdCloud&&) noexcept;
  void Build(std::vector<Eigen::Vector3f> pts);
  /// k nearest neighbours of q: indices and squared distances, nearest first. Returns count.
  int Knn(const Eigen::Vector3d& q, int k, int* idx, float* d2) const;
  const Eigen::Vector3f& point(int i) const { return pts_[static_cast<std::size_t>(i)]; }
  std::size_t size() const { return pts_.size(); }

 private:
  struct Tree;
  std::vector<Eigen::Vector3f> pts_;
  std::unique_ptr<Tree> tree_;
};

/// A plane n^T x + d = 0 (|n| = 1) fitted by PCA: the normal is the least-variance direction.
struct PlaneFit {
  Eigen::Vector3d n_w = Eigen::Vector3d::UnitZ();
  double d = 0;
  Eigen::Vector3d eig = Eigen::Vector3d::Zero();  ///< covariance eigenvalues, ascending [m^2]
};
/// Plane through the points idx[0..n) of `cloud`; false when one lies max_dist_m or farther
/// from it. The caller judges the spread from `eig` (points on one line fit no plane).
bool FitPlane(const KdCloud& cloud, const int* idx, int n, double max_dist_m, PlaneFit& out);

struct LocalMapConfig {
  int window_keyframes = 30;     ///< keyframes kept in the local map
  double edge_voxel_m = 0.2;     ///< [m]
  double planar_voxel_m = 0.4;   ///< [m]
};

class LocalMap {
 public:
  explicit LocalMap(const LocalMapConfig& cfg) : cfg_(cfg) {}
  /// Adds a keyframe's features (world frame), drops the oldest beyond the window, rebuilds.
  void AddKeyframe(std::vector<Eigen::Vector3d> edge_w, std::vector<Eigen::Vector3d> planar_w);
  /// Replaces every keyframe (oldest first; the last window_keyframes are kept), rebuilds once:
  /// after a loop closure moved them.
  void Replace(std::vector<std::vector<Eigen::Vector3d>> edge_w, std::vector<std::vector<Eigen::Vector3d>> planar_w);
  const KdCloud& edges() const { return edges_; }
  const KdCloud& planars() const { return planars_; }
  std::size_t keyframes() const { return kfs_.size(); }
  bool empty() const { return kfs_.empty(); }

 private:
  struct Kf { std::vector<Eigen::Vector3d> edge_w, planar_w; };
  void Rebuild();
  LocalMapConfig cfg_;
  std::deque<Kf> kfs_;
  KdCloud edges_, planars_;
};

}  // namespace vins::lins
