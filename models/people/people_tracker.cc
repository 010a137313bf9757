#include "models/people/people_tracker.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "models/core/error.h"

namespace omnilrf::people {
void PeopleTrackerOptions::Validate() const { core::CheckRules(*this, "tracker"); }

PeopleTracker::PeopleTracker(const PeopleTrackerOptions& options) : options_(options) {
  options_.Validate();
}

void PeopleTracker::Step(double time_seconds, const std::vector<Eigen::Vector2d>& candidates) {
  if (!std::isfinite(time_seconds) || (started_ && time_seconds < time_)) {
    throw core::InvalidInput("PeopleTracker::Step: time " + std::to_string(time_seconds) +
                             " s goes backwards or is not finite");
  }
  const double dt = started_ ? time_seconds - time_ : 0.0;
  time_ = time_seconds;
  started_ = true;

  // Predict (constant velocity, white acceleration noise).
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = f(1, 3) = dt;
  const double q = options_.acceleration_sigma * options_.acceleration_sigma;
  Eigen::Matrix4d process = Eigen::Matrix4d::Zero();
  const double dt2 = dt * dt, dt3 = dt2 * dt / 2.0, dt4 = dt2 * dt2 / 4.0;
  for (int k = 0; k < 2; ++k) {
    process(k, k) = dt4 * q;
    process(k, k + 2) = process(k + 2, k) = dt3 * q;
    process(k + 2, k + 2) = dt2 * q;
  }
  for (PersonTrack& t : tracks_) {
    t.position += dt * t.velocity;
    t.covariance = f * t.covariance * f.transpose() + process;
  }

  // Gated greedy assignment, closest pairs first (deterministic: ties by index).
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    for (size_t j = 0; j < candidates.size(); ++j) {
      const double d = (candidates[j] - tracks_[i].position).norm();
      if (d <= options_.gate_meters) pairs.emplace_back(d, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> track_used(tracks_.size(), false), candidate_used(candidates.size(), false);
  candidate_tracks_.assign(candidates.size(), 0);
  const double r = options_.measurement_sigma_meters * options_.measurement_sigma_meters;
  for (const auto& [d, i, j] : pairs) {
    if (track_used[i] || candidate_used[j]) continue;
    track_used[i] = candidate_used[j] = true;
    PersonTrack& t = tracks_[i];
    candidate_tracks_[j] = t.id;
    // Kalman update with a position measurement.
    Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
    h(0, 0) = h(1, 1) = 1.0;
    const Eigen::Matrix2d s = h * t.covariance * h.transpose() + r * Eigen::Matrix2d::Identity();
    const Eigen::Matrix<double, 4, 2> gain = t.covariance * h.transpose() * s.inverse();
    Eigen::Vector4d state;
    state << t.position, t.velocity;
    state += gain * (candidates[j] - t.position);
    t.covariance = (Eigen::Matrix4d::Identity() - gain * h) * t.covariance;
    t.position = state.head<2>();
    t.velocity = state.tail<2>();
    const double speed = t.velocity.norm();
    if (speed > options_.max_speed_meters_per_second) {
      t.velocity *= options_.max_speed_meters_per_second / speed;
    }
    ++t.hits;
    t.misses = 0;
    t.max_displacement_meters = std::max(t.max_displacement_meters, (t.position - t.birth).norm());
    if (t.hits >= options_.confirm_hits &&
        t.max_displacement_meters >= options_.confirm_motion_meters) {
      t.confirmed = true;
    }
  }
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (!track_used[i]) ++tracks_[i].misses;
  }
  std::erase_if(tracks_, [&](const PersonTrack& t) {
    return t.misses > (t.confirmed ? options_.max_misses : options_.max_tentative_misses);
  });
  for (size_t j = 0; j < candidates.size(); ++j) {
    if (candidate_used[j]) continue;
    PersonTrack t;
    t.id = next_id_++;
    candidate_tracks_[j] = t.id;
    t.position = t.birth = candidates[j];
    t.covariance.setZero();
    t.covariance(0, 0) = t.covariance(1, 1) = r;
    const double v = options_.max_speed_meters_per_second / 2.0;
    t.covariance(2, 2) = t.covariance(3, 3) = v * v;
    t.hits = 1;
    t.confirmed = options_.confirm_hits <= 1 && options_.confirm_motion_meters <= 0.0;
    tracks_.push_back(t);
  }
}

std::vector<PersonTrack> PeopleTracker::Reported() const {
  std::vector<PersonTrack> out;
  for (const PersonTrack& t : tracks_) {
    if (t.confirmed && t.misses <= options_.report_misses) out.push_back(t);
  }
  return out;
}

}  // namespace omnilrf::people
