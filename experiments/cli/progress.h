// A one-line progress display on stderr, shown only when stderr is a terminal.
#pragma once

#include <string>

namespace omnilrf::experiments::cli {

class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled) {}
  ~Progress() { Finish(); }
  void Set(const std::string& label, double fraction);
  void Finish();

 private:
  bool enabled_;
  bool drawn_ = false;
  int last_percent_ = -1;
  std::string last_label_;
};

}  // namespace omnilrf::experiments::cli
