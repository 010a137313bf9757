// The TUM and KITTI trajectory formats, as evo (Grupp 2017, github.com/MichaelGrupp/evo) and the
// KITTI odometry benchmark (Geiger et al. 2012) read them. omnilrf trajectories are planar
// (SE(2)); both formats are 3D, so a pose is written on the x–y plane (z = 0) with its rotation
// about z, and read back the same way:
//
//   TUM   `t x y z qx qy qz qw` (Sturm et al. 2012): time in seconds, position in metres, a unit
//         quaternion (Hamilton, scalar last). Written with qx = qy = 0, qz = sin(θ/2),
//         qw = cos(θ/2) under a "# timestamp tx ty tz qx qy qz qw" header.
//   KITTI `r00 r01 r02 x r10 r11 r12 y r20 r21 r22 z`: the 3 × 4 matrix [R|t] row-major, one pose
//         per line, no times and no header. The plane is x–y (rotation about z, as omnilrf writes
//         it), not the x–z ground plane of KITTI's camera frame.
//
// Reading projects a pose to SE(2): z is dropped (a planar robot's height carries no
// information here), θ = atan2(R10, R00). A rotation whose axis is tilted from z by more than
// TrajectoryReadOptions::max_tilt_degrees is refused with "<file>:<line>: rotation is not about z
// ..."; a quaternion whose norm is not 1 ± 1e-3, or a KITTI R that is not a rotation to 1e-3, is
// refused too. Lines starting with '#' and blank lines are skipped in both formats; every other
// line must have exactly 8 (TUM) or 12 (KITTI) finite numbers.
//
// Numbers are written with the shortest text that reads back to the same double, so a written
// trajectory reads back to the original up to the rounding of θ through sin/cos (≈ 1e-16 rad).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/io/trajectory.h"

namespace omnilrf::experiments::io {

class LineReader;

std::vector<TrajectoryPose> ReadTumTrajectory(LineReader& reader, double max_tilt_degrees = 1.0);
std::string TumTrajectoryToText(const std::vector<TrajectoryPose>& trajectory);

// `times_seconds`, when not empty, gives the time of pose k; it must have one entry per pose
// (else core::DataError naming the reader's file). Empty: pose k has time k.
std::vector<TrajectoryPose> ReadKittiTrajectory(LineReader& reader,
                                                std::span<const double> times_seconds = {},
                                                double max_tilt_degrees = 1.0);
std::string KittiTrajectoryToText(const std::vector<TrajectoryPose>& trajectory);

// A KITTI times file: one finite time in seconds per line ('#' and blank lines skipped).
std::vector<double> ReadTimes(LineReader& reader);

namespace internal {
// The next line that is neither blank nor a '#' comment, split into `fields`; false at the end.
bool NextTrajectoryLine(LineReader& reader, std::vector<std::string_view>* fields);
// Parses fields[0, names.size()) as finite numbers into `values`; the reader's Fail names the
// 1-based column and its name. Shared by the three trajectory readers; `fields` has at least
// names.size() entries.
void ParseTrajectoryColumns(const LineReader& reader, const std::vector<std::string_view>& fields,
                            std::span<const char* const> names, double* values);
}  // namespace internal

}  // namespace omnilrf::experiments::io
