// Drift-free map metrics (map_align.hpp): maps sampled from a scene's true surfaces and moved
// by known rigid motions; the aligned error must recover the motion and the local error must
// see through motions that differ between blocks.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "vins/eval/map_align.hpp"
#include "vins/eval/map_error.hpp"
#include "vins/lidar_sim/scene.hpp"

namespace vins::eval {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kNoiseM = 0.01;

/// Surfaces we can sample: rectangles origin + a u + b v and vertical cylinders' sides.
struct Surfaces {
  struct Quad { Eigen::Vector3d o, u, v; };
  struct Cyl { Eigen::Vector3d base; double r, h; };
  std::vector<Quad> quads;
  std::vector<Cyl> cyls;
  void AddQuad(const Eigen::Vector3d& o, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    quads.push_back({o, u, v});
  }
  void AddTo(lidar_sim::Scene& scene) const {
    for (const auto& q : quads) scene.Add(lidar_sim::MakeQuad(q.o, q.u, q.v));
    for (const auto& c : cyls) scene.Add(lidar_sim::MakeCylinder(c.base, c.r, c.h));
  }
  /// About `per_m2` points per square metre, each with isotropic Gaussian noise kNoiseM.
  std::vector<Eigen::Vector3d> Sample(double per_m2, std::mt19937& rng) const {
    std::uniform_real_distribution<double> u01(0, 1);
    std::normal_distribution<double> noise(0, kNoiseM);
    std::vector<Eigen::Vector3d> pts;
    auto jitter = [&] { return Eigen::Vector3d(noise(rng), noise(rng), noise(rng)); };
    for (const auto& q : quads) {
      const int n = static_cast<int>(per_m2 * q.u.cross(q.v).norm());
      for (int i = 0; i < n; ++i) pts.push_back(q.o + u01(rng) * q.u + u01(rng) * q.v + jitter());
    }
    for (const auto& c : cyls) {
      const int n = static_cast<int>(per_m2 * 2 * M_PI * c.r * c.h);
      for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * u01(rng);
        pts.push_back(c.base + Eigen::Vector3d(c.r * std::cos(a), c.r * std::sin(a), c.h * u01(rng)) +
                      jitter());
      }
    }
    return pts;
  }
};

/// A 16 m room with its corner at (x0, 0, 0): floor, two walls, a diagonal wall and a pillar,
/// so every rigid direction is constrained.
void AddRoom(Surfaces& s, double x0) {
  s.AddQuad({x0, 0, 0}, {16, 0, 0}, {0, 16, 0});
  s.AddQuad({x0, 0, 0}, {0, 16, 0}, {0, 0, 5});
  s.AddQuad({x0, 16, 0}, {16, 0, 0}, {0, 0, 5});
  s.AddQuad({x0 + 4, 3, 0}, {8, 6, 0}, {0, 0, 4});
  s.cyls.push_back({{x0 + 12, 5, 0}, 0.5, 4});
}

Eigen::Isometry3d Motion(const Eigen::Vector3d& t, const Eigen::Vector3d& axis, double angle_deg,
                         const Eigen::Vector3d& about) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle_deg * kDeg, axis.normalized()).toRotationMatrix();
  T.translation() = about + t - T.linear() * about;
  return T;
}

std::vector<Eigen::Vector3f> Moved(const std::vector<Eigen::Vector3d>& pts, const Eigen::Isometry3d& T) {
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : pts) out.push_back((T * p).cast<float>());
  return out;
}

TEST(MapAlign, RecoversAKnownRigidMotionAndTheNoiseFloor) {
  Surfaces s;  // a 40 m square around the origin: ground, two outer walls, a room inside
  s.AddQuad({-20, -20, 0}, {40, 0, 0}, {0, 40, 0});
  s.AddQuad({-20, -20, 0}, {0, 40, 0}, {0, 0, 6});
  s.AddQuad({-20, 20, 0}, {40, 0, 0}, {0, 0, 6});
  AddRoom(s, -2);
  lidar_sim::Scene scene;
  s.AddTo(scene);
  scene.Build();
  std::mt19937 rng(7);
  // 0.3 m and 2 deg about a tilted axis through the world origin (up to 0.7 m at the walls).
  const Eigen::Isometry3d T_map_scene = Motion({0.2, -0.15, 0.15}, {0.2, -0.3, 1}, 2.0, {0, 0, 0});
  const auto map = Moved(s.Sample(4, rng), T_map_scene);
  ASSERT_GT(map.size(), 5000u);

  const MapErrorResult raw = MapError(map, scene);
  const AlignedMapErrorResult r = AlignedMapError(map, scene);
  EXPECT_GT(raw.rmse_m, 0.15);
  EXPECT_TRUE(r.alignment.converged);
  EXPECT_NEAR(r.aligned.rmse_m, kNoiseM, 0.002);
  EXPECT_EQ(r.aligned.points, raw.points);
  // The recovered transform undoes the applied one.
  const Eigen::Isometry3d residual = r.alignment.T_scene_map * T_map_scene;
  EXPECT_LT(residual.translation().norm(), 0.005);
  EXPECT_LT(Eigen::AngleAxisd(residual.rotation()).angle() / kDeg, 0.02);
  EXPECT_NEAR(r.alignment.rotation_deg(), 2.0, 0.02);
  // Locally the map is as crisp as its noise.
  EXPECT_NEAR(r.local.rmse_m, kNoiseM, 0.002);
}

TEST(MapAlign, BlocksMovedDifferentlyAreCrispLocallyButNotGlobally) {
  Surfaces a, b;
  AddRoom(a, 1);   // one 20 m cube (cubes start at the map's minimum corner)
  AddRoom(b, 23);  // the next cube along x
  lidar_sim::Scene scene;
  a.AddTo(scene);
  b.AddTo(scene);
  scene.Build();
  std::mt19937 rng(11);
  auto map = Moved(a.Sample(4, rng), Motion({0.25, -0.2, 0.1}, {0.1, 0.2, 1}, 1.5, {9, 8, 2}));
  const auto mb = Moved(b.Sample(4, rng), Motion({-0.25, 0.3, -0.1}, {-0.2, 0.1, 1}, -1.5, {31, 8, 2}));
  map.insert(map.end(), mb.begin(), mb.end());

  const AlignedMapErrorResult r = AlignedMapError(map, scene);
  EXPECT_GT(MapError(map, scene).rmse_m, 0.15);
  EXPECT_GT(r.aligned.rmse_m, 0.1);  // one rigid motion cannot undo two
  EXPECT_EQ(r.blocks, 2u);
  EXPECT_EQ(r.blocks_aligned, 2u);
  EXPECT_NEAR(r.local.rmse_m, kNoiseM, 0.002);
  EXPECT_EQ(r.local.points, r.aligned.points);

  // Cubes large enough to hold both rooms cannot undo the two motions either.
  MapAlignOptions big;
  big.block_m = 60;
  EXPECT_GT(AlignedMapError(map, scene, big).local.rmse_m, 0.1);
}

TEST(MapAlign, UnconstrainedDirectionsAreLeftAlone) {
  // A lone floor fixes z, roll and pitch only: the shift along x and y stays, unharmed.
  lidar_sim::Scene scene;
  scene.Add(lidar_sim::MakeQuad({-20, -20, 0}, {40, 0, 0}, {0, 40, 0}));
  scene.Build();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-15, 15);
  std::normal_distribution<double> noise(0, kNoiseM);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 5000; ++i) pts.emplace_back(u(rng), u(rng), noise(rng));
  const Eigen::Isometry3d T_map_scene = Motion({1.0, 0.5, 0.2}, {1, 0, 0}, 1.0, {0, 0, 0});
  std::vector<Eigen::Vector3d> map;
  for (const auto& p : pts) map.push_back(T_map_scene * p);
  const RigidAlignment a = AlignToScene(map, scene);
  EXPECT_TRUE(a.converged);
  double s2 = 0;
  for (const auto& p : map) s2 += std::pow(scene.Distance(a.T_scene_map * p), 2);
  EXPECT_NEAR(std::sqrt(s2 / map.size()), kNoiseM, 0.002);
  EXPECT_TRUE(std::isfinite(a.T_scene_map.translation().norm()));
  EXPECT_LT(a.T_scene_map.translation().head<2>().norm(), 0.05);  // no step along the floor
}

TEST(MapAlign, OptionsAreValidated) {
  EXPECT_EQ(MapAlignOptions{}.Validate(), "");
  MapAlignOptions o;
  o.block_m = 0;
  EXPECT_NE(o.Validate().find("block_m"), std::string::npos);
  o = {};
  o.trim_fraction = 1;
  EXPECT_NE(o.Validate(), "");
  EXPECT_EQ(AlignedMapError({}, lidar_sim::Scene{}).aligned.points, 0u);
}

}  // namespace
}  // namespace vins::eval
