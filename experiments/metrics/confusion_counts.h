// True/false positives and negatives of a binary decision (a detection, the target label) and
// the thesis' accuracy, Eq. 5.9: ACC = (TP + TN) / (P + N).
#pragma once

#include <cstdint>

namespace omnilrf::experiments::metrics {

struct ConfusionCounts {
  std::int64_t tp = 0, tn = 0, fp = 0, fn = 0;
  // (tp + tn) / (tp + tn + fp + fn); 0 when nothing was counted.
  double Accuracy() const;
  ConfusionCounts& operator+=(const ConfusionCounts& other);
};

}  // namespace omnilrf::experiments::metrics
