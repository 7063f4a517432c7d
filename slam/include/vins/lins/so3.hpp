#pragma once
// SO(3) helpers for the error-state filter (right perturbation: R <- R Exp(dtheta)).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "vins/ins/rotation.hpp"

namespace vins::lins {

using ins::Skew;  // [v]x, one definition for both filters

/// Exp: so(3) -> SO(3) (Rodrigues).
inline Eigen::Matrix3d Exp(const Eigen::Vector3d& w) {
  const double th = w.norm();
  if (th < 1e-10) return Eigen::Matrix3d::Identity() + Skew(w);
  return Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}

/// Log: SO(3) -> so(3).
inline Eigen::Vector3d Log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace vins::lins
