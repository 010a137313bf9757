#include "experiments/metrics/confusion_counts.h"

namespace omnilrf::experiments::metrics {

double ConfusionCounts::Accuracy() const {
  const std::int64_t all = tp + tn + fp + fn;
  return all > 0 ? static_cast<double>(tp + tn) / static_cast<double>(all) : 0.0;
}

ConfusionCounts& ConfusionCounts::operator+=(const ConfusionCounts& o) {
  tp += o.tp;
  tn += o.tn;
  fp += o.fp;
  fn += o.fn;
  return *this;
}

}  // namespace omnilrf::experiments::metrics
