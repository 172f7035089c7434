// Similarity transforms x ↦ s R x + t of 3-space: the relation between repeated texels (Sec. 4.1).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace nrg {

/// A similarity transform x ↦ s R x + t: rotation R, uniform scale s > 0, translation t (mesh units).
struct Similarity {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1;

  /// The image of point x.
  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return s * (R * x) + t; }
  /// The image of direction d (rotated, not scaled or moved).
  [[nodiscard]] Eigen::Vector3d rotate(const Eigen::Vector3d& d) const { return R * d; }
  /// The inverse transform.
  [[nodiscard]] Similarity inverse() const { return {R.transpose(), -(R.transpose() * t) / s, 1 / s}; }
  /// The composition: (a * b)(x) = a(b(x)).
  [[nodiscard]] Similarity operator*(const Similarity& b) const { return {R * b.R, s * (R * b.t) + t, s * b.s}; }
  /// The 4×4 homogeneous matrix [s R, t; 0 0 0 1].
  [[nodiscard]] Eigen::Matrix4d matrix() const {
    Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
    M.topLeftCorner<3, 3>() = s * R;
    M.topRightCorner<3, 1>() = t;
    return M;
  }
  /// The transform that scales by exp(sigma) and rotates by the rotation vector omega (radians)
  /// about the point c, then moves by tau: x ↦ c + exp(σ) Rot(ω) (x − c) + τ.
  [[nodiscard]] static Similarity fromIncrement(const Eigen::Vector3d& omega, double sigma, const Eigen::Vector3d& tau,
                                                const Eigen::Vector3d& c = Eigen::Vector3d::Zero()) {
    const double angle = omega.norm();
    const Eigen::Matrix3d R =
        angle > 0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    const double s = std::exp(sigma);
    return {R, c + tau - s * (R * c), s};
  }
};

}  // namespace nrg
