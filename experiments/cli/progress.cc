#include "experiments/cli/progress.h"

#include <algorithm>
#include <cstdio>

namespace omnilrf::experiments::cli {

void Progress::Set(const std::string& label, double fraction) {
  if (!enabled_) return;
  const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
  if (percent == last_percent_ && label == last_label_) return;
  last_percent_ = percent;
  last_label_ = label;
  const int filled = percent / 5;
  std::fprintf(stderr, "\r\033[K%-40.40s [%.*s%*s] %3d%%", label.c_str(), filled,
               "####################", 20 - filled, "", percent);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::Finish() {
  if (enabled_ && drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
}

}  // namespace omnilrf::experiments::cli
