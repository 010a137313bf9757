// Reader for CARMEN robot logs (the text format of the CARMEN toolkit's logger, Montemerlo,
// Roy & Thrun 2003; the format of the Radish / Freiburg SLAM benchmark logs of Kümmerle et al.
// 2009), plain or gzip-compressed. See ../shared/data/README.md for the logs this is tested on.
//
// Messages read (fields separated by blanks; `host` is a word, every other field a number):
//   FLASER n r1..rn x y theta odom_x odom_y odom_theta timestamp host logger_timestamp
//   ROBOTLASER1 laser_type start_angle field_of_view angular_resolution maximum_range accuracy
//       remission_mode n r1..rn m rem1..remm laser_x laser_y laser_theta robot_x robot_y
//       robot_theta tv rv forward_safety_dist side_safety_dist turn_axis timestamp host
//       logger_timestamp
//   ODOM x y theta tv rv accel timestamp host logger_timestamp
//   PARAM name value ...   (kept in `params`; robot_front_laser_max declares a maximum range)
// Skipped and counted, never rejected: comments (#), blank lines, and every other message type
// (NEFF, SYNC, RLASER, RAWLASER*, TRUEPOS, ...).
//
// Beam geometry of FLASER (which carries none), by beam count n, first beam at -90° (right),
// angles counter-clockwise:
//   180 → 1° steps, 360 → 0.5° steps (the 180° field is half-open: last beam at 89° / 89.5°);
//   181 → 1° steps, 361 → 0.5° steps (180° inclusive: last beam at +90°);
//   any other n → 180° spread evenly over n beams with both ends included, π/(n−1) apart (the
//   convention of the odd SICK counts; n = 1 is a single beam straight ahead).
// ROBOTLASER1 carries its own start angle and angular resolution, which are used as given.
//
// "No return": CARMEN logs write a beam without an echo as a sensor-specific maximum code
// (81.83 m in intel, 81.91 m in fr079, 50 m in aces; others use 51.1 m, 32.76 m, ...), often
// undeclared. The reader takes the largest finite range over all kept laser records; if it occurs
// on at least `min_no_return_repeats` beams it is the code. A false positive only costs the few
// beams at the log's true maximum, while a missed code would put phantom walls at 80 m, hence the
// low default. Every beam at or above the no-return threshold becomes +infinity and range_max is
// set to the largest double below the threshold. The threshold is, by precedence:
// options.max_range_meters, the detected code, ROBOTLASER1's maximum_range field, the PARAM
// robot_front_laser_max; with none of these range_max is +infinity.
//
// Numbers: a range of "inf" (as ROS-to-CARMEN converters write) is a no-return beam; any other
// non-finite number (NaN in any field, inf in a pose or time) is a DataError, as are negative
// ranges, wrong field counts, beam counts outside [1, 100000] and non-numeric fields. Every
// error reads "<file>:<line>: <problem>".
//
// Records keep file order. Timestamps that go backwards are kept and counted in the warnings.
//
// Quirks of the GMapping-corrected benchmark logs (intel, aces, fr079), handled here:
//  - FLASER odom_x odom_y odom_theta equal the corrected x y theta on every scan, so they are not
//    raw odometry. With OdometrySource::kAuto the reader then takes each scan's odometry_pose
//    from the ODOM lines instead and sets odometry_from_odom_lines, so that truth never leaks
//    into a method's input.
//  - The ODOM stream is re-anchored at every scan: each FLASER is followed by an "ODOM <the
//    scan's corrected pose> 0 0 0 0 host 0" line (timestamp 0, or in intel now and then a
//    corrupt clock such as 5.33 s in the middle of a 2500 s log), and the ODOM lines after it
//    continue from that corrected pose. The reader drops these anchor lines (counted) and
//    re-chains the ODOM poses into one continuous raw odometry: the motion between consecutive
//    ODOM lines is kept, the jump at each anchor is discarded (odometry_rechained). A log
//    without anchor lines keeps its ODOM poses bit for bit. In a re-chained log a scan's
//    odometry_pose is the ODOM line just before it in the file (written at the scan's time),
//    not OdometryTrack at the scan's time: intel's ODOM clock stalls during turns (seven lines
//    of one 30° turn share a timestamp), so interpolating by time put 20° errors into the
//    odometry increments between scans.
//  - ODOM lines are written out of time order by up to ~1 s (sorting them by time fits the
//    relations better than file order does), and some timestamps are garbage (1e-42, or 5 s in
//    the middle of a 1000 s clock). OdometryTrack drops records far behind the clock and sorts
//    the rest by time.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "models/core/pose2.h"
#include "models/sensors/laser_scan.h"

namespace omnilrf::experiments::io {

// Which laser messages become scans. CARMEN's logger writes the same front-laser scan both as
// ROBOTLASER1 and as FLASER (the old format), so keeping both would duplicate every scan.
enum class CarmenLaserMessages {
  kPreferRobotLaser1,  // ROBOTLASER1 if the log has any, otherwise FLASER
  kFlaserOnly,
  kRobotLaser1Only,
  kBoth,  // every FLASER and ROBOTLASER1 record, in file order
};

// Where CarmenLaserRecord::odometry_pose comes from.
enum class OdometrySource {
  // The ODOM lines when every laser record's odometry fields equal its reported pose (as in the
  // corrected logs) and the log has ODOM lines; otherwise the record's own fields.
  kAuto,
  kRecordFields,  // FLASER odom_* / ROBOTLASER1 robot pose, as written
  kOdomLines,     // OdometryTrack of the ODOM lines at the scan's time (error if there are none)
};

struct CarmenReadOptions {
  // Readings at or above this many meters are no-return beams; overrides the detected code and
  // any declared maximum. Unset: detect the code (see the file comment).
  std::optional<double> max_range_meters;
  // Readings below this are not points (some drivers write 0 for "no reading").
  double min_range_meters = 0.001;
  // How many beams must carry the log's largest range for it to count as the no-return code.
  int min_no_return_repeats = 3;
  CarmenLaserMessages laser_messages = CarmenLaserMessages::kPreferRobotLaser1;
  OdometrySource odometry_source = OdometrySource::kAuto;
  // ODOM records stamped more than this many seconds before the latest earlier ODOM are taken
  // as corrupt clocks and left out of OdometryTrack (lines written out of time order by up to
  // ~1 s are normal in the benchmark logs and are sorted instead).
  double odometry_max_time_lag_seconds = 5.0;

  // Throws core::InvalidOptions naming the field when a value is out of range.
  void Validate() const;
};

enum class CarmenLaserKind { kFlaser, kRobotLaser1 };

struct CarmenLaserRecord {
  // Ranges in meters (no-return beams as +infinity); time = the message's timestamp.
  sensors::LaserScan scan;
  // FLASER x y theta / ROBOTLASER1 robot_x robot_y robot_theta. In the *-corrected logs this is
  // a SLAM estimate: use it as reference truth only, never as a method's input.
  core::Pose2 reported_pose;
  // The raw odometry a method may use: FLASER odom_x odom_y odom_theta, or (see OdometrySource
  // and CarmenLog::odometry_from_odom_lines) the ODOM lines at the scan's time. ROBOTLASER1 has
  // no separate odometry field; its own value is the robot pose.
  core::Pose2 odometry_pose;
  // FLASER: equals reported_pose (no separate field); ROBOTLASER1: laser_x laser_y laser_theta.
  core::Pose2 laser_pose;
  double timestamp_seconds = 0.0;         // the message's (IPC) timestamp, log clock
  double logger_timestamp_seconds = 0.0;  // when the logger wrote it
  // ROBOTLASER1's maximum_range field (meters); unset for FLASER.
  std::optional<double> declared_max_range_meters;
  CarmenLaserKind kind = CarmenLaserKind::kFlaser;
  int line = 0;  // 1-based line in the file, for messages about this record
};

struct CarmenOdometryRecord {
  core::Pose2 pose;  // raw odometry (x y theta), meters / radians
  double translational_velocity_meters_per_second = 0.0;
  double rotational_velocity_radians_per_second = 0.0;
  double acceleration_meters_per_second2 = 0.0;
  double timestamp_seconds = 0.0;
  double logger_timestamp_seconds = 0.0;
  int line = 0;
};

// Raw odometry as a function of time, from ODOM records: records stamped more than
// `max_time_lag_seconds` before the latest earlier record are dropped (corrupt clocks), the rest
// are stable-sorted by time. At() interpolates linearly (the angle along the shorter arc), takes
// the first of several records with the same time, and holds the first / last pose outside the
// covered time span. Value type; thread-compatible.
class OdometryTrack {
 public:
  OdometryTrack() = default;
  explicit OdometryTrack(std::span<const CarmenOdometryRecord> records,
                         double max_time_lag_seconds = 5.0);

  // Odometry pose at `time_seconds`; identity when the track is empty.
  core::Pose2 At(double time_seconds) const;
  // True when `time_seconds` lies within [begin_time, end_time].
  bool Covers(double time_seconds) const;

  bool empty() const { return times_.empty(); }
  size_t size() const { return times_.size(); }
  size_t dropped() const { return dropped_; }
  double begin_time_seconds() const { return times_.empty() ? 0.0 : times_.front(); }
  double end_time_seconds() const { return times_.empty() ? 0.0 : times_.back(); }

 private:
  std::vector<double> times_;
  std::vector<core::Pose2> poses_;
  size_t dropped_ = 0;
};

// Where the no-return threshold of a log came from.
enum class NoReturnSource { kNone, kOption, kDetected, kRobotLaser1Field, kParam };
const char* ToString(NoReturnSource source);

struct CarmenLog {
  std::string path;
  std::vector<CarmenLaserRecord> scans;
  std::vector<CarmenOdometryRecord> odometry;
  std::map<std::string, std::string> params;  // PARAM name → value (the last one wins)

  // The largest-range code found by detection (meters), even when an option overrode it.
  std::optional<double> detected_no_return_code_meters;
  // PARAM robot_front_laser_max, when present and numeric.
  std::optional<double> declared_max_range_meters;
  // The threshold applied to FLASER records (+infinity when none); ROBOTLASER1 records without
  // an option or detected code use their own maximum_range field.
  double no_return_threshold_meters = 0.0;
  NoReturnSource no_return_source = NoReturnSource::kNone;
  size_t no_return_beams = 0;  // beams set to +infinity
  size_t total_beams = 0;

  size_t lines = 0;
  size_t comment_lines = 0;
  size_t blank_lines = 0;
  // Message types skipped (unknown types, and FLASER/ROBOTLASER1 dropped by laser_messages).
  std::map<std::string, size_t> skipped_messages;
  size_t scan_time_backwards = 0;      // scans whose timestamp is below the previous scan's
  size_t odometry_time_backwards = 0;  // the same for ODOM
  // ODOM anchor lines dropped: timestamp 0, a copy of the previous scan's reported pose.
  size_t odometry_anchor_lines_dropped = 0;
  // True when the ODOM poses were re-chained across anchor lines (see the file comment).
  bool odometry_rechained = false;
  // ODOM records the odometry track left out for a corrupt timestamp.
  size_t odometry_bad_time_dropped = 0;
  // True when odometry_pose of the scans was taken from the ODOM lines (see OdometrySource).
  bool odometry_from_odom_lines = false;
  // Human-readable notes about tolerated oddities (backwards time, unparsable PARAM values).
  std::vector<std::string> warnings;

  // The ODOM records as a time function.
  OdometryTrack odometry_track;

  // One line: counts, beams per scan, no-return code and its source, e.g. for a CLI to print.
  std::string Summary() const;
};

// Reads a CARMEN log (plain or .gz). Throws core::DataError("<path>:<line>: <problem>") on
// malformed input and core::DataError("<path>: cannot open: ...") when the file cannot be read.
CarmenLog ReadCarmenLog(const std::string& path, const CarmenReadOptions& options = {});
// The same from an open reader (e.g. text in memory); the log's path is the reader's.
class LineReader;
CarmenLog ReadCarmenLog(LineReader& reader, const CarmenReadOptions& options = {});

// The FLASER beam geometry for `beam_count` beams (see the file comment): sets angle_min and
// angle_increment of `*scan`.
void SetFlaserGeometry(size_t beam_count, sensors::LaserScan* scan);

}  // namespace omnilrf::experiments::io
