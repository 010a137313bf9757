#include "models/core/pose2.h"

#include <cmath>
#include <cstdio>
#include <ostream>

#include "models/core/angles.h"

namespace omnilrf::core {

Pose2::Pose2(double x_meters, double y_meters, double theta_radians)
    : x_(x_meters), y_(y_meters), theta_(NormalizeAngle(theta_radians)) {}

Pose2 Pose2::operator*(const Pose2& other) const {
  const double c = std::cos(theta_);
  const double s = std::sin(theta_);
  return Pose2(x_ + c * other.x_ - s * other.y_, y_ + s * other.x_ + c * other.y_,
               theta_ + other.theta_);
}

Pose2 Pose2::Inverse() const {
  const double c = std::cos(theta_);
  const double s = std::sin(theta_);
  return Pose2(-c * x_ - s * y_, s * x_ - c * y_, -theta_);
}

Eigen::Vector2d Pose2::TransformPoint(const Eigen::Vector2d& point) const {
  const double c = std::cos(theta_);
  const double s = std::sin(theta_);
  return {x_ + c * point.x() - s * point.y(), y_ + s * point.x() + c * point.y()};
}

Eigen::Matrix2d Pose2::RotationMatrix() const {
  const double c = std::cos(theta_);
  const double s = std::sin(theta_);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

double Pose2::TranslationDistance(const Pose2& other) const {
  return std::hypot(x_ - other.x_, y_ - other.y_);
}

double Pose2::RotationDistance(const Pose2& other) const {
  return std::abs(AngleDifference(theta_, other.theta_));
}

bool Pose2::IsApprox(const Pose2& other, double tolerance_meters, double tolerance_radians) const {
  return TranslationDistance(other) <= tolerance_meters &&
         RotationDistance(other) <= tolerance_radians;
}

std::string Pose2::ToString() const {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), "(%.6g m, %.6g m, %.6g deg)", x_, y_,
                RadiansToDegrees(theta_));
  return buffer;
}

std::ostream& operator<<(std::ostream& os, const Pose2& pose) { return os << pose.ToString(); }

}  // namespace omnilrf::core
