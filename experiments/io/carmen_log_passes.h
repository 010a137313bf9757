// The passes of ReadCarmenLog (carmen_log.h), one job each, in the order it runs them:
//   ParseLines               tokenise every line, parse FLASER / ROBOTLASER1 / ODOM / PARAM,
//                            count comments, blanks and other messages, drop ODOM anchors
//   KeepLaserMessages        keep the laser messages CarmenReadOptions::laser_messages asks for
//   ReadDeclaredMaxRange     PARAM robot_front_laser_max, or a warning
//   ApplyNoReturnThreshold   detect the no-return code, choose the threshold, mark the beams
//   RechainOdometry          one continuous raw odometry across the anchor lines
//   ChooseOdometrySource     the scans' odometry_pose from their own fields or the ODOM lines
//   AddOdometryWarnings      notes on anchors, corrupt clocks and the odometry source
//   CheckTimeOrder           backwards timestamps, counted and noted
// Each is unit-tested on its own (tests/io/carmen_log_test.cc). For ReadCarmenLog and its tests;
// the format and its quirks are described in carmen_log.h.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "experiments/io/carmen_log.h"
#include "experiments/io/line_reader.h"

namespace omnilrf::experiments::io::carmen {

// `value` as an ostream writes it, for messages.
std::string FormatNumber(double value);

// Parses one message's blank-separated fields (fields[0] is its type). Every failure is a
// core::DataError naming the reader's file and line, the field, its 1-based position and value.
CarmenLaserRecord ParseFlaser(const LineReader& reader,
                              const std::vector<std::string_view>& fields);
CarmenLaserRecord ParseRobotLaser1(const LineReader& reader,
                                   const std::vector<std::string_view>& fields);
CarmenOdometryRecord ParseOdom(const LineReader& reader,
                               const std::vector<std::string_view>& fields);

// True when `odometry` is an anchor line: it directly follows a laser record (`previous_laser`,
// null otherwise), is stamped 0 or more than `max_time_lag_seconds` before that record, and
// repeats its reported pose exactly.
bool IsOdometryAnchor(const CarmenOdometryRecord& odometry, const CarmenLaserRecord* previous_laser,
                      double max_time_lag_seconds);

// What ParseLines leaves for the later passes besides the records in CarmenLog.
struct LineIndex {
  // The ODOM anchor lines dropped: (index in CarmenLog::odometry of the next ODOM record, pose).
  std::vector<std::pair<size_t, core::Pose2>> anchors;
  // Per scan, how many (kept) ODOM records came before it in the file.
  std::vector<size_t> odometry_before_scan;
  bool has_robot_laser = false;
};

// Reads every line of `reader` into `*log`: scans and odometry in file order (anchor lines left
// out and counted), PARAM values (the last one wins), comment / blank / skipped-message counts
// and the line count.
LineIndex ParseLines(LineReader& reader, double odometry_max_time_lag_seconds, CarmenLog* log);

// Whether a laser record of `kind` is kept under `messages` (kPreferRobotLaser1 keeps FLASER only
// when the log has no ROBOTLASER1).
bool KeepsLaserMessage(CarmenLaserMessages messages, bool has_robot_laser, CarmenLaserKind kind);
// Drops the laser records `messages` does not keep (counted as skipped messages), and their
// entries of index->odometry_before_scan.
void KeepLaserMessages(CarmenLaserMessages messages, LineIndex* index, CarmenLog* log);

// Sets log->declared_max_range_meters from PARAM robot_front_laser_max when it is a positive
// number; otherwise (present but not one) adds a warning.
void ReadDeclaredMaxRange(CarmenLog* log);

// The largest finite range over all scans, if at least `min_repeats` beams carry it.
std::optional<double> DetectNoReturnCode(const std::vector<CarmenLaserRecord>& scans,
                                         int min_repeats);

struct NoReturnThreshold {
  double meters = 0.0;
  NoReturnSource source = NoReturnSource::kNone;
};
// The threshold for `record`, by precedence: the option, the detected code, the record's own
// ROBOTLASER1 maximum_range, the PARAM; +infinity (kNone) without any of them. Reads
// log.detected_no_return_code_meters and log.declared_max_range_meters.
NoReturnThreshold NoReturnThresholdFor(const CarmenReadOptions& options, const CarmenLog& log,
                                       const CarmenLaserRecord& record);

// Detects the no-return code, sets the log's threshold and its source, and finishes every scan:
// time, range_min, range_max just below its threshold, beams at or above it as +infinity
// (counted with the beams that were already infinite).
void ApplyNoReturnThreshold(const CarmenReadOptions& options, CarmenLog* log);

// Re-chains `*odometry` across `anchors` (see carmen_log.h): each pose becomes the previous one
// moved by the motion between the two lines as written, the anchor standing in for the line
// before it. Returns false, changing nothing, when there are no anchors.
bool RechainOdometry(const std::vector<std::pair<size_t, core::Pose2>>& anchors,
                     std::vector<CarmenOdometryRecord>* odometry);

// Whether the scans' odometry comes from the ODOM lines: always for kOdomLines, never for
// kRecordFields; for kAuto when the log has scans and an odometry track and every scan's
// odometry fields equal its reported pose. Reads log.odometry_track.
bool UsesOdomLines(OdometrySource source, const CarmenLog& log);
// Sets the scans' odometry_pose from the ODOM lines when UsesOdomLines says so (the ODOM line
// before each scan in a re-chained log, the track at the scan's time otherwise) and
// log->odometry_from_odom_lines. Throws core::DataError when asked to and there are none.
void ChooseOdometrySource(OdometrySource source, const std::vector<size_t>& odometry_before_scan,
                          CarmenLog* log);

// Warnings for dropped anchor lines, records left out of the track and an automatic switch to
// the ODOM lines.
void AddOdometryWarnings(OdometrySource source, CarmenLog* log);

// Counts scans and ODOM records whose timestamp goes backwards; warns about the first three
// scans (with their line), the scan total beyond three and the ODOM count.
void CheckTimeOrder(CarmenLog* log);

}  // namespace omnilrf::experiments::io::carmen
