// One 2D laser scan, with the field names of ROS sensor_msgs/LaserScan.
// Beam i points at angle_min + i * angle_increment (radians, counter-clockwise, 0 = straight ahead
// along the sensor's x axis). A beam is valid when its range is finite and within
// [range_min, range_max]; "no return" is stored as +infinity (ROS convention for "nothing
// detected"), never as a point.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace omnilrf::sensors {

struct LaserScan {
  double angle_min = 0.0;        // radians, angle of beam 0
  double angle_increment = 0.0;  // radians between beams
  double range_min = 0.0;        // meters; shorter readings are invalid
  double range_max = 0.0;        // meters; longer readings are invalid
  double time = 0.0;             // seconds, acquisition time of the scan
  std::vector<double> ranges;    // meters, one per beam

  size_t size() const { return ranges.size(); }
  double angle_max() const {
    return ranges.empty() ? angle_min
                          : angle_min + angle_increment * static_cast<double>(ranges.size() - 1);
  }
  double BeamAngle(size_t i) const { return angle_min + angle_increment * static_cast<double>(i); }
  bool IsValid(size_t i) const;
  size_t ValidCount() const;

  // The end point of beam i in the sensor frame (meters); only meaningful for valid beams.
  Eigen::Vector2d Point(size_t i) const;
  // End points of all valid beams, in beam order, in the sensor frame.
  std::vector<Eigen::Vector2d> ToPoints() const;
};

}  // namespace omnilrf::sensors
