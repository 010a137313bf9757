#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "experiments/cli/command.h"
#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::experiments::cli {

std::string DefaultDataDir() {
  if (const char* env = std::getenv("OMNILRF_DATA"); env && *env) return env;
  const std::filesystem::path source(OMNILRF_SOURCE_DIR);
  std::error_code ec;
  if (std::filesystem::is_directory(source / "data" / "real", ec)) {
    return (source / "data" / "real").string();
  }
  return (source / ".." / "shared" / "data").lexically_normal().string();
}

void AddDataDirOption(CLI::App* command, std::string* data_dir) {
  *data_dir = DefaultDataDir();
  command
      ->add_option("--data-dir", *data_dir,
                   "real public data (default: $OMNILRF_DATA, else data/real in the project if "
                   "present, else ../shared/data beside it; scripts/fetch-data.sh gets it)")
      ->capture_default_str();
}

void AddScanTopicOption(CLI::App* command, std::string* scan_topic) {
  command->add_option("--scan-topic", *scan_topic,
                      "for a ROS1 .bag: the sensor_msgs/LaserScan topic to read (default: the "
                      "bag's only LaserScan topic)");
}

std::pair<int, int> ParseTimes(const std::string& text, const std::string& what,
                               const std::string& expected) {
  int a = 0, b = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> a >> x >> b) || (x != 'x' && x != 'X') || !in.eof() || a <= 0 || b <= 0) {
    throw core::InvalidOptions(what + " \"" + text + "\"; expected " + expected);
  }
  return {a, b};
}

std::string& CommandLine() {
  static std::string line;
  return line;
}

bool ShowProgress() { return isatty(STDERR_FILENO) == 1; }

namespace {

// A validator accepting numbers for which `holds` is true; the message names the rule.
CLI::Validator NumberRule(bool (*holds)(double), const std::string& rule) {
  return CLI::Validator(
      [holds, rule](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value)) {
          return "must be a number " + rule + ", got '" + text + "'";
        }
        return holds(value) ? std::string() : "must be " + rule + ", got " + text;
      },
      rule);
}

}  // namespace

void PoseOptions::Add(CLI::App* app, const std::string& what) {
  command = app;
  app->add_option("--x", x_meters, what + " x (m; default: the scene's sensor pose)");
  app->add_option("--y", y_meters, what + " y (m)");
  app->add_option("--theta-deg", theta_degrees, what + " heading (deg)");
}

core::Pose2 PoseOptions::Or(const core::Pose2& sensor_pose) const {
  if (command->count("--x") || command->count("--y") || command->count("--theta-deg")) {
    return core::Pose2(x_meters, y_meters, core::DegreesToRadians(theta_degrees));
  }
  return sensor_pose;
}

CLI::Validator Positive() {
  return NumberRule([](double v) { return v > 0.0; }, "> 0");
}

CLI::Validator NonNegative() {
  return NumberRule([](double v) { return v >= 0.0; }, ">= 0");
}

}  // namespace omnilrf::experiments::cli
