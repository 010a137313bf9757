// Rigid motion in the plane, SE(2): a rotation by `theta` followed by a translation (x, y).
// Composition follows the usual convention: (a * b) maps a point from frame b to frame a's parent,
// i.e. (a * b).TransformPoint(p) == a.TransformPoint(b.TransformPoint(p)).
// Angles are kept normalised to [-π, π). Value type; thread-compatible.
#pragma once

#include <Eigen/Core>
#include <iosfwd>
#include <string>

namespace omnilrf::core {

class Pose2 {
 public:
  constexpr Pose2() = default;
  Pose2(double x_meters, double y_meters, double theta_radians);

  static Pose2 Identity() { return Pose2(); }

  double x() const { return x_; }
  double y() const { return y_; }
  double theta() const { return theta_; }
  Eigen::Vector2d translation() const { return {x_, y_}; }

  // this ∘ other.
  Pose2 operator*(const Pose2& other) const;
  Pose2& operator*=(const Pose2& other) { return *this = *this * other; }
  Pose2 Inverse() const;
  // The pose of `to` in the frame of `from`: from⁻¹ ∘ to.
  static Pose2 Between(const Pose2& from, const Pose2& to) { return from.Inverse() * to; }

  Eigen::Vector2d TransformPoint(const Eigen::Vector2d& point) const;
  Eigen::Matrix2d RotationMatrix() const;

  // Euclidean distance of the translations and the absolute wrapped angle difference.
  double TranslationDistance(const Pose2& other) const;
  double RotationDistance(const Pose2& other) const;

  // True when translations differ by at most `tolerance_meters` and angles by `tolerance_radians`.
  bool IsApprox(const Pose2& other, double tolerance_meters = 1e-9,
                double tolerance_radians = 1e-9) const;

  std::string ToString() const;

 private:
  double x_ = 0.0;
  double y_ = 0.0;
  double theta_ = 0.0;
};

std::ostream& operator<<(std::ostream& os, const Pose2& pose);

}  // namespace omnilrf::core
