#include "vins/lins/local_map.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <nanoflann.hpp>
#include <unordered_set>

namespace vins::lins {
namespace {

struct VoxelKey {
  std::int64_t operator()(const Eigen::Vector3d& p, double inv) const {
    const std::int64_t x = static_cast<std::int64_t>(std::floor(p.x() * inv)) & 0x1FFFFF;
    const std::int64_t y = static_cast<std::int64_t>(std::floor(p.y() * inv)) & 0x1FFFFF;
    const std::int64_t z = static_cast<std::int64_t>(std::floor(p.z() * inv)) & 0x1FFFFF;
    return (x << 42) | (y << 21) | z;
  }
};

struct CloudAdaptor {
  const std::vector<Eigen::Vector3f>* pts = nullptr;
  std::size_t kdtree_get_point_count() const { return pts->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return (*pts)[i][static_cast<int>(d)]; }
  template <class B> bool kdtree_get_bbox(B&) const { return false; }
};

using TreeT = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>,
                                                  CloudAdaptor, 3, std::uint32_t>;

}  // namespace

struct KdCloud::Tree {
  CloudAdaptor adaptor;
  std::unique_ptr<TreeT> index;
};

std::vector<Eigen::Vector3d> VoxelDownsample(const std::vector<Eigen::Vector3d>& pts, double voxel_m) {
  std::vector<Eigen::Vector3d> out;
  std::unordered_set<std::int64_t> seen;
  seen.reserve(pts.size() * 2);
  const double inv = 1.0 / voxel_m;
  VoxelKey key;
  for (const auto& p : pts)
    if (seen.insert(key(p, inv)).second) out.push_back(p);
  return out;
}

KdCloud::KdCloud() = default;
KdCloud::~KdCloud() = default;
KdCloud::KdCloud(KdCloud&&) noexcept = default;
KdCloud& KdCloud::operator=(KdCloud&&) noexcept = default;

void KdCloud::Build(std::vector<Eigen::Vector3f> pts) {
  pts_ = std::move(pts);
  tree_ = std::make_unique<Tree>();
  tree_->adaptor.pts = &pts_;
  tree_->index = std::make_unique<TreeT>(3, tree_->adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  if (!pts_.empty()) tree_->index->buildIndex();
}

int KdCloud::Knn(const Eigen::Vector3d& q, int k, int* idx, float* d2) const {
  if (!tree_ || pts_.empty()) return 0;
  const float qf[3] = {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
  std::uint32_t ui[32];
  k = std::min(k, 32);
  nanoflann::KNNResultSet<float, std::uint32_t> rs(static_cast<std::uint32_t>(k));
  rs.init(ui, d2);
  tree_->index->findNeighbors(rs, qf, nanoflann::SearchParams(10));
  const int n = static_cast<int>(rs.size());
  for (int i = 0; i < n; ++i) idx[i] = static_cast<int>(ui[i]);
  return n;
}

void LocalMap::AddKeyframe(std::vector<Eigen::Vector3d> edge_w, std::vector<Eigen::Vector3d> planar_w) {
  kfs_.push_back({std::move(edge_w), std::move(planar_w)});
  Rebuild();
}

void LocalMap::Replace(std::vector<std::vector<Eigen::Vector3d>> edge_w, std::vector<std::vector<Eigen::Vector3d>> planar_w) {
  kfs_.clear();
  for (std::size_t i = 0; i < edge_w.size() && i < planar_w.size(); ++i)
    kfs_.push_back({std::move(edge_w[i]), std::move(planar_w[i])});
  Rebuild();
}

void LocalMap::Rebuild() {
  while (static_cast<int>(kfs_.size()) > cfg_.window_keyframes) kfs_.pop_front();
  // Newest keyframes first: where voxels overlap, the most recent observation wins.
  auto merge = [&](bool edge, double voxel) {
    std::vector<Eigen::Vector3f> out;
    std::unordered_set<std::int64_t> seen;
    const double inv = 1.0 / voxel;
    VoxelKey key;
    for (auto it = kfs_.rbegin(); it != kfs_.rend(); ++it)
      for (const auto& p : edge ? it->edge_w : it->planar_w)
        if (seen.insert(key(p, inv)).second) out.push_back(p.cast<float>());
    return out;
  };
  edges_.Build(merge(true, cfg_.edge_voxel_m));
  planars_.Build(merge(false, cfg_.planar_voxel_m));
}

bool FitPlane(const KdCloud& cloud, const int* idx, int n, double max_dist_m, PlaneFit& out) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int j = 0; j < n; ++j) mean += cloud.point(idx[j]).cast<double>();
  mean /= n;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d e = cloud.point(idx[j]).cast<double>() - mean;
    C += e * e.transpose();
  }
  C /= n;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C);  // closed-form 3x3
  out.eig = es.eigenvalues();
  out.n_w = es.eigenvectors().col(0);
  out.d = -out.n_w.dot(mean);
  for (int j = 0; j < n; ++j)
    if (!(std::abs(out.n_w.dot(cloud.point(idx[j]).cast<double>()) + out.d) < max_dist_m)) return false;
  return true;
}

}  // namespace vins::lins
