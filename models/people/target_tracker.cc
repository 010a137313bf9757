#include "models/people/target_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "models/core/error.h"

namespace omnilrf::people {
namespace {

constexpr const char* kOwner = "TargetTrackerOptions";

std::vector<TargetCandidate> AsCandidates(std::span<const TargetObservation> observations) {
  std::vector<TargetCandidate> out;
  out.reserve(observations.size());
  for (const auto& o : observations) out.push_back({o.appearance, o.position});
  return out;
}

}  // namespace

double MeanSimilarity(const Appearance& a, const Appearance& b) {
  const auto bc = Similarity(a, b);
  return (bc[0] + bc[1] + bc[2] + bc[3]) / 4.0;
}

void TargetTrackerOptions::Validate() const {
  appearance.Validate();
  laser.Validate();
  core::RequireOption(keep_min_similarity >= 0.0 && keep_min_similarity <= 1.0, kOwner,
                      "keep_min_similarity", keep_min_similarity, "in [0, 1]");
  core::RequireOption(update_min_similarity >= 0.0 && update_min_similarity <= 1.0, kOwner,
                      "update_min_similarity", update_min_similarity, "in [0, 1]");
  core::RequireOption(reacquire_min_mean_similarity >= 0.0 && reacquire_min_mean_similarity <= 1.0,
                      kOwner, "reacquire_min_mean_similarity", reacquire_min_mean_similarity,
                      "in [0, 1]");
  core::RequireOption(reacquire_gate_meters > 0.0, kOwner, "reacquire_gate_meters",
                      reacquire_gate_meters, "> 0");
  core::RequireOption(reacquire_speed_meters_per_second >= 0.0, kOwner,
                      "reacquire_speed_meters_per_second", reacquire_speed_meters_per_second,
                      ">= 0");
  core::RequireOption(reacquire_max_gate_meters >= reacquire_gate_meters, kOwner,
                      "reacquire_max_gate_meters", reacquire_max_gate_meters,
                      ">= reacquire_gate_meters");
}

TargetTracker::TargetTracker(const TargetTrackerOptions& options)
    : options_(options), database_(options.appearance), laser_(options.laser) {
  options_.Validate();
}

void TargetTracker::Initialise(double time_seconds, std::span<const TargetObservation> observations,
                               size_t target_index) {
  if (target_index >= observations.size()) {
    throw core::InvalidInput("TargetTracker::Initialise: target index " +
                             std::to_string(target_index) + " of " +
                             std::to_string(observations.size()) + " detections");
  }
  const auto& target = observations[target_index];
  database_.Initialise({target.appearance, target.position}, time_seconds);
  anchor_ = target.appearance;
  last_estimate_ = target.position;
  last_seen_seconds_ = time_seconds;
  if (options_.fuse_laser_tracks) {
    std::vector<Eigen::Vector2d> positions;
    for (const auto& o : observations) positions.push_back(o.position);
    laser_.Step(time_seconds, positions);
    target_track_id_ = TrackNearest(target.position);
  }
}

int TargetTracker::TrackNearest(const Eigen::Vector2d& position) const {
  int id = 0;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : laser_.tracks()) {
    if (t.misses != 0) continue;
    const double d = (t.position - position).norm();
    if (d < best) {
      best = d;
      id = t.id;
    }
  }
  return best <= options_.laser.gate_meters ? id : 0;
}

std::optional<size_t> TargetTracker::ObservationOfTrack(
    const PersonTrack& track, std::span<const TargetObservation> observations) const {
  std::optional<size_t> best;
  double best_d = options_.laser.gate_meters;
  for (size_t i = 0; i < observations.size(); ++i) {
    const double d = (observations[i].position - track.position).norm();
    if (d <= best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

std::optional<size_t> TargetTracker::Reacquire(double time_seconds,
                                               std::span<const TargetObservation> observations,
                                               double* similarity) const {
  const double unseen = std::max(0.0, time_seconds - last_seen_seconds_);
  const double gate = std::min(
      options_.reacquire_max_gate_meters,
      options_.reacquire_gate_meters + options_.reacquire_speed_meters_per_second * unseen);
  std::optional<size_t> best;
  double best_score = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < observations.size(); ++i) {
    const double d = (observations[i].position - last_estimate_).norm();
    if (d > gate) continue;
    // The thesis' rule against the latest appearance or the first one (a partly hidden last view
    // may have drifted the database): every coefficient at its threshold. Or a mean coefficient
    // of reacquire_min_mean_similarity against both (lighting moves one histogram alone; a
    // passer-by who resembles the latest view still differs from the first).
    double mean = -1.0, least = 1.0;
    for (const Appearance* reference : {&database_.target().appearance, &anchor_}) {
      const auto bc = Similarity(*reference, observations[i].appearance);
      const double m = (bc[0] + bc[1] + bc[2] + bc[3]) / 4.0;
      least = std::min(least, m);
      bool pass = true;
      for (size_t k = 0; k < 4; ++k) pass &= bc[k] >= options_.appearance.thresholds[k];
      if (pass) mean = std::max(mean, m);
    }
    if (mean < 0.0 && least >= options_.reacquire_min_mean_similarity) mean = least;
    if (mean < 0.0) continue;
    // Appearance first; the distance only breaks near-ties (two people dressed alike).
    const double score = mean - 0.05 * d / gate;
    if (score > best_score) {
      best_score = score;
      best = i;
      *similarity = mean;
    }
  }
  return best;
}

TargetDecision TargetTracker::Step(double time_seconds,
                                   std::span<const TargetObservation> observations) {
  TargetDecision decision;
  if (!database_.initialised()) return decision;
  if (!options_.fuse_laser_tracks) {
    const auto candidates = AsCandidates(observations);
    decision.observation = database_.Update(candidates, time_seconds);
    if (decision.observation) {
      decision.estimate = observations[*decision.observation].position;
      decision.similarity = 1.0;
    }
    return decision;
  }

  std::vector<Eigen::Vector2d> positions;
  for (const auto& o : observations) positions.push_back(o.position);
  laser_.Step(time_seconds, positions);

  const PersonTrack* track = nullptr;
  for (const auto& t : laser_.tracks()) {
    if (t.id == target_track_id_) track = &t;
  }
  if (track != nullptr && track->misses == 0) {
    if (const auto i = ObservationOfTrack(*track, observations)) {
      // Against the latest view and the first one: a view that drifted the database (taken
      // while a passer-by swapped into the track) does not carry the label on.
      const double s =
          std::min(MeanSimilarity(database_.target().appearance, observations[*i].appearance),
                   MeanSimilarity(anchor_, observations[*i].appearance));
      if (s >= options_.keep_min_similarity) {
        decision.observation = i;
        decision.similarity = s;
      } else {
        track = nullptr;  // the assignment swapped people: look again by appearance
        target_track_id_ = 0;
      }
    }
  } else if (track != nullptr) {
    // Missed: hidden, unless the target is plainly there (the assignment gave its detection to
    // a neighbour's track).
    double s = 0.0;
    last_estimate_ = track->position;
    decision.observation = Reacquire(time_seconds, observations, &s);
    if (!decision.observation) {
      decision.hidden = true;
      decision.estimate = track->position;
      return decision;
    }
    decision.similarity = s;
    target_track_id_ = TrackNearest(observations[*decision.observation].position);
  }
  if (!decision.observation) {
    double s = 0.0;
    decision.observation = Reacquire(time_seconds, observations, &s);
    if (decision.observation) {
      decision.similarity = s;
      target_track_id_ = TrackNearest(observations[*decision.observation].position);
    } else {
      target_track_id_ = 0;
      decision.hidden = true;
      decision.estimate = last_estimate_;
      return decision;
    }
  }
  const auto& seen = observations[*decision.observation];
  // A view joins the database only when it resembles the first one too (no drift onto a
  // passer-by the label was wrongly given to).
  if (std::min(decision.similarity, MeanSimilarity(anchor_, seen.appearance)) >=
      options_.update_min_similarity) {
    database_.Initialise({seen.appearance, seen.position}, time_seconds);
  }
  decision.estimate = seen.position;
  last_estimate_ = seen.position;
  last_seen_seconds_ = time_seconds;
  return decision;
}

}  // namespace omnilrf::people
