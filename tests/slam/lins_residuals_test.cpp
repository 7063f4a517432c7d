// Residual Jacobians of LINS (point-to-plane, point-to-line) vs numerical differentiation,
// eq. (4)'s distance, curvature (eq. 3) and the degeneracy analysis (eq. 1-2) on synthetic
// constraint sets with a known answer.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

#include "vins/lins/degeneracy.hpp"
#include "vins/lins/features.hpp"
#include "vins/lins/residuals.hpp"
#include "vins/lins/so3.hpp"

namespace vins::lins {
namespace {

class ResidualJacobian : public ::testing::TestWithParam<int> {};

TEST_P(ResidualJacobian, PlaneAndLineMatchNumerical) {
  std::mt19937 rng(GetParam());
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(u(rng), u(rng), u(rng)));
  const Eigen::Vector3d p(5 * u(rng), 5 * u(rng), u(rng));
  const Eigen::Vector3d pb(10 * u(rng), 10 * u(rng), 2 * u(rng));
  const Eigen::Vector3d n = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  const double d = u(rng);
  const Eigen::Vector3d c(u(rng), u(rng), u(rng));
  const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  Eigen::Matrix<double, 1, 6> Jp;
  Eigen::Matrix<double, 2, 6> Jl;
  const double r0 = PointToPlane(R, p, pb, n, d, &Jp);
  const Eigen::Vector2d l0 = PointToLine(R, p, pb, c, dir, &Jl);
  const double h = 1e-7;
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> e = Eigen::Matrix<double, 6, 1>::Zero();
    e[k] = h;
    const Eigen::Matrix3d Rk = R * Exp(e.head<3>());
    const Eigen::Vector3d pk = p + e.tail<3>();
    EXPECT_NEAR((PointToPlane(Rk, pk, pb, n, d, nullptr) - r0) / h, Jp(0, k), 1e-5);
    const Eigen::Vector2d dl = (PointToLine(Rk, pk, pb, c, dir, nullptr) - l0) / h;
    EXPECT_NEAR(dl[0], Jl(0, k), 1e-5);
    EXPECT_NEAR(dl[1], Jl(1, k), 1e-5);
  }
  // |r_line| equals eq. (4)'s distance.
  const Eigen::Vector3d q = R * pb + p;
  EXPECT_NEAR(l0.norm(), PointToLineDistance(q, c, c + 2.5 * dir), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Seeds, ResidualJacobian, ::testing::Range(1, 9));

TEST(LinsResiduals, PointToLineDistanceKnownAnswer) {
  // Point (0, 3, 4) from the x axis: distance 5.
  EXPECT_NEAR(PointToLineDistance({0, 3, 4}, {-1, 0, 0}, {2, 0, 0}), 5.0, 1e-12);
}

TEST(LinsFeatures, CurvatureZeroOnLineHighAtCorner) {
  std::vector<ScanPoint> ring;
  for (int i = 0; i < 21; ++i) {  // a straight wall, then a corner at i = 10
    ScanPoint s;
    s.p_b = i <= 10 ? Eigen::Vector3f(5, -1 + 0.1f * i, 0) : Eigen::Vector3f(5 - 0.1f * (i - 10), 0, 0);
    s.range = s.p_b.norm();
    ring.push_back(s);
  }
  ComputeCurvature(ring, 3);
  EXPECT_LT(ring[5].curvature, 1e-6);  // on the straight part
  EXPECT_GT(ring[10].curvature, 0.02);  // at the corner
  EXPECT_LT(ring[0].curvature, 0);      // no full window
}

std::vector<Constraint> Planes(const std::vector<Eigen::Vector3d>& normals, int per_plane) {
  std::vector<Constraint> cs;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const auto& n : normals)
    for (int i = 0; i < per_plane; ++i) {
      // Ray towards the plane, not grazing.
      Eigen::Vector3d r = (-n + 0.5 * Eigen::Vector3d(u(rng), u(rng), u(rng))).normalized();
      cs.push_back({n, r, 5.0});
    }
  return cs;
}

TEST(LinsDegeneracy, CorridorIsDegenerateAlongItsAxis) {
  // Walls (+-y) and floor/ceiling (+-z) only: x is unconstrained (seed 000 eq. 2).
  const auto cs = Planes({{0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, 50);
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  for (const auto& c : cs) {
    Eigen::Matrix<double, 1, 6> J;
    J << (c.r_b * c.rho).cross(c.n_w).transpose(), c.n_w.transpose();
    JtJ += J.transpose() * J;
  }
  DegeneracyConfig cfg;
  const DegeneracyResult r = AnalyzeDegeneracy(cs, Eigen::Matrix3d::Identity(), JtJ, cfg);
  EXPECT_TRUE(r.degenerate);
  EXPECT_TRUE(r.degenerate_zhang);
  EXPECT_NEAR(std::abs(r.dir_w.x()), 1.0, 1e-6);
  EXPECT_LT(r.eig_F(0), 1e-9);
  EXPECT_GT(r.eig_F(1), 10);
  EXPECT_EQ(r.degenerate_directions, 1);
}

TEST(LinsDegeneracy, OpenGroundIsDegenerateInBothHorizontalDirections) {
  const auto cs = Planes({{0, 0, 1}}, 300);  // an open court: ground only
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  for (const auto& c : cs) {
    Eigen::Matrix<double, 1, 6> J;
    J << (c.r_b * c.rho).cross(c.n_w).transpose(), c.n_w.transpose();
    JtJ += J.transpose() * J;
  }
  const DegeneracyResult r = AnalyzeDegeneracy(cs, Eigen::Matrix3d::Identity(), JtJ, DegeneracyConfig{});
  EXPECT_TRUE(r.degenerate);
  EXPECT_EQ(r.degenerate_directions, 2);
  EXPECT_LT(std::abs(r.dir_w.z()), 1e-6);  // the weak direction is horizontal
}

TEST(LinsDegeneracy, WeakDirectionProjectorHonoursTheInformationCap) {
  DegeneracyResult d;
  d.eig_F << 60, 150, 1200;
  d.U_F = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d u0 = d.U_F.col(0), u1 = d.U_F.col(1);
  const Eigen::Matrix3d both = WeakDirectionProjector(d, 0.15);
  EXPECT_TRUE(both.isApprox(u0 * u0.transpose() + u1 * u1.transpose(), 1e-12));
  const Eigen::Matrix3d first = WeakDirectionProjector(d, 0.15, 100.0);
  EXPECT_TRUE(first.isApprox(u0 * u0.transpose(), 1e-12));
  EXPECT_TRUE(WeakDirectionProjector(d, 0.15, 50.0).isZero());
  // Projectors of the same eigenbasis commute: D1 + D2 - D1 D2 is the union (LinsOdometry).
  const Eigen::Matrix3d D1 = WeakDirectionProjector(d, 0.06);  // u0 alone (60 < 72)
  EXPECT_TRUE((D1 + first - D1 * first).isApprox(u0 * u0.transpose(), 1e-12));  // overlap once
  EXPECT_TRUE((D1 + both - D1 * both).isApprox(both, 1e-12));
}

TEST(LinsDegeneracy, BoxRoomIsNotDegenerate) {
  const auto cs = Planes({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}}, 200);
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  for (const auto& c : cs) {
    Eigen::Matrix<double, 1, 6> J;
    J << (c.r_b * c.rho).cross(c.n_w).transpose(), c.n_w.transpose();
    JtJ += J.transpose() * J;
  }
  const DegeneracyResult r = AnalyzeDegeneracy(cs, Eigen::Matrix3d::Identity(), JtJ, DegeneracyConfig{});
  EXPECT_FALSE(r.degenerate);
  EXPECT_FALSE(r.degenerate_zhang);
  EXPECT_EQ(r.degenerate_directions, 0);
  EXPECT_GT(r.eig_F(0), 0.1 * r.eig_F(2));
}

}  // namespace
}  // namespace vins::lins
