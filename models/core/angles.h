// Angle helpers. Every angle in omnilrf is in radians unless its name says `_degrees`.
#pragma once

#include <cmath>
#include <numbers>

namespace omnilrf::core {

inline constexpr double kPi = std::numbers::pi;

constexpr double DegreesToRadians(double degrees) { return degrees * (kPi / 180.0); }
constexpr double RadiansToDegrees(double radians) { return radians * (180.0 / kPi); }

// Wraps an angle into [-π, π). Exact for inputs already in range (no rounding drift).
inline double NormalizeAngle(double radians) {
  if (radians >= -kPi && radians < kPi) return radians;
  double wrapped = std::fmod(radians + kPi, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

// Smallest signed difference a - b, in [-π, π).
inline double AngleDifference(double a, double b) { return NormalizeAngle(a - b); }

}  // namespace omnilrf::core
