#include "perception/tracking/people_tracker.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "common/errors.h"

namespace cleanmap::perception {

struct PeopleTracker::Track {
  int id;
  std::unique_ptr<TrackFilter> filter;
  double last_update;
  int updates = 0;
  std::vector<TrackPointEstimate> points;
};

// A chain of unassociated detections that may become a track.
struct PeopleTracker::Candidate {
  struct Hit {
    double t;
    Eigen::Vector2d p;
    int64_t tag;
  };
  std::vector<Hit> hits;
};

namespace {

TrackPointEstimate Estimate(double t, const TrackFilter& filter, int64_t tag) {
  const TrackState x = filter.mean();
  const TrackCovariance p = filter.covariance();
  return {t, x(0), x(2), x(1), x(3), p(0, 0) + p(2, 2), tag};
}

}  // namespace

PeopleTracker::PeopleTracker(const TrackerConfig& config) : config_(config) {
  if (!(config.gate_probability > 0 && config.gate_probability < 1)) {
    throw InvalidInput("gate_probability must be within (0, 1)");
  }
  if (!(config.std_limit > 0)) throw InvalidInput("std_limit must be > 0");
  if (config.detectors.empty()) throw InvalidInput("the tracker needs at least one detector");
  for (const auto& d : config.detectors) {
    if (d.seq_size < 1 || !(d.seq_time >= 0) || !(d.noise_std.minCoeff() > 0)) {
      throw InvalidInput("detector '" + d.name + "' needs seq_size >= 1, seq_time >= 0, noise > 0");
    }
  }
  // For 2 degrees of freedom the chi^2 quantile has a closed form: -2 ln(P).
  gate_ = -2.0 * std::log(config.gate_probability);
}

PeopleTracker::~PeopleTracker() = default;

void PeopleTracker::Predict(double t) {
  if (t <= time_) return;  // dt = 0, or late data: applied at the current time
  const double dt = time_ < -1e299 ? 0.0 : t - time_;
  for (auto& track : tracks_) track->filter->Predict(dt);
  time_ = t;
}

void PeopleTracker::Drop(bool all) {
  const double limit2 = config_.std_limit * config_.std_limit;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    const TrackCovariance p = (*it)->filter->covariance();
    if (all || p(0, 0) + p(2, 2) > limit2 || !p.allFinite()) {
      finished_.push_back({(*it)->id, std::move((*it)->points)});
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
}

std::vector<int> PeopleTracker::AssociateNearest(const std::vector<std::vector<double>>& d2,
                                                 size_t detections) const {
  // Global nearest neighbour, greedy: the closest gated pair first.
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t i = 0; i < d2.size(); ++i) {
    for (size_t j = 0; j < d2[i].size(); ++j) {
      if (d2[i][j] <= gate_) pairs.emplace_back(d2[i][j], i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> track_of(detections, -1);
  std::vector<bool> taken(d2.size(), false);
  for (const auto& [d, i, j] : pairs) {
    if (taken[i] || track_of[j] >= 0) continue;
    taken[i] = true;
    track_of[j] = static_cast<int>(i);
  }
  return track_of;
}

// NNJPDA: JPDA association probabilities, then each detection to the track with the highest
// probability. The marginals use the cheap-JPDA approximation (Fitzgerald): polynomial in the
// number of tracks and detections, so crowds cannot stall it as the exhaustive enumeration did.
std::vector<int> PeopleTracker::AssociateNnJpda(const std::vector<std::vector<double>>& d2,
                                                const std::vector<std::vector<double>>& likelihood,
                                                size_t detections) const {
  const size_t tracks = d2.size();
  std::vector<double> track_sum(tracks, 0.0), detection_sum(detections, 0.0);
  std::vector<std::vector<double>> g(tracks, std::vector<double>(detections, 0.0));
  for (size_t i = 0; i < tracks; ++i) {
    for (size_t j = 0; j < detections; ++j) {
      if (d2[i][j] > gate_) continue;
      g[i][j] = config_.detection_probability * likelihood[i][j];
      track_sum[i] += g[i][j];
      detection_sum[j] += g[i][j];
    }
  }
  const double b = config_.clutter_density * (1.0 - config_.detection_probability);
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t i = 0; i < tracks; ++i) {
    for (size_t j = 0; j < detections; ++j) {
      if (g[i][j] <= 0) continue;
      const double beta = g[i][j] / (track_sum[i] + detection_sum[j] - g[i][j] + b);
      const double beta_none = b / (track_sum[i] + b);
      if (beta > beta_none) pairs.emplace_back(-beta, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> track_of(detections, -1);
  std::vector<bool> taken(tracks, false);
  for (const auto& [negative_beta, i, j] : pairs) {
    if (taken[i] || track_of[j] >= 0) continue;
    taken[i] = true;
    track_of[j] = static_cast<int>(i);
  }
  return track_of;
}

void PeopleTracker::Initiate(const DetectorModel& model, double t,
                             const std::vector<std::pair<Eigen::Vector2d, int64_t>>& positions) {
  auto& chains = candidates_[model.name];
  // Forget chains that can no longer reach seq_size within seq_time.
  chains.erase(
      std::remove_if(chains.begin(), chains.end(),
                     [&](const Candidate& c) { return t - c.hits.front().t > model.seq_time; }),
      chains.end());
  std::vector<bool> extended(chains.size(), false);
  // Within one frame, detections closer than the noise allows are one person seen twice.
  const double duplicate_radius =
      3.0 * model.noise_std.maxCoeff() * (model.model == ObservationModel::kPolar ? 2.0 : 1.0) +
      0.05;
  std::vector<Eigen::Vector2d> used;
  for (const auto& [p, tag] : positions) {
    if (std::any_of(used.begin(), used.end(),
                    [&](const Eigen::Vector2d& q) { return (p - q).norm() < duplicate_radius; })) {
      continue;
    }
    used.push_back(p);
    // The chain whose last hit could have walked here, nearest first.
    int best = -1;
    double best_distance = 1e300;
    for (size_t c = 0; c < chains.size(); ++c) {
      if (extended[c]) continue;
      const auto& [last_t, last_p, last_tag] = chains[c].hits.back();
      const double reach = config_.max_initiation_speed * std::max(0.0, t - last_t) +
                           3.0 * model.noise_std.maxCoeff() + 0.1;
      const double distance = (p - last_p).norm();
      if (distance <= reach && distance < best_distance && t > last_t) {
        best = static_cast<int>(c);
        best_distance = distance;
      }
    }
    if (best < 0) {
      chains.push_back({{{t, p, tag}}});
      extended.push_back(true);
      continue;
    }
    chains[static_cast<size_t>(best)].hits.push_back({t, p, tag});
    extended[static_cast<size_t>(best)] = true;
  }
  for (auto it = chains.begin(); it != chains.end();) {
    if (static_cast<int>(it->hits.size()) < model.seq_size) {
      ++it;
      continue;
    }
    const auto& [t0, p0, tag0] = it->hits.front();
    const auto& [t1, p1, tag1] = it->hits.back();
    const Eigen::Vector2d v =
        t1 > t0 ? Eigen::Vector2d((p1 - p0) / (t1 - t0)) : Eigen::Vector2d::Zero();
    TrackState x(p1.x(), v.x(), p1.y(), v.y());
    TrackCovariance cov = TrackCovariance::Zero();
    const double pos_var = std::pow(model.noise_std.maxCoeff(), 2) *
                           (model.model == ObservationModel::kPolar ? 4.0 : 1.0);
    const double vel_var = config_.initial_velocity_std * config_.initial_velocity_std;
    cov.diagonal() << pos_var, vel_var, pos_var, vel_var;
    auto track = std::make_unique<Track>();
    track->id = next_id_++;
    track->filter = MakeFilter(config_.filter, config_.motion, x, cov, config_.particles,
                               static_cast<unsigned>(track->id));
    track->last_update = t;
    track->updates = static_cast<int>(it->hits.size());
    // The chain's detections, with the new track's velocity and initial uncertainty.
    for (const auto& hit : it->hits) {
      track->points.push_back({hit.t, hit.p.x(), hit.p.y(), v.x(), v.y(), 2.0 * pos_var, hit.tag});
    }
    tracks_.push_back(std::move(track));
    it = chains.erase(it);
  }
}

void PeopleTracker::Process(const std::string& detector, double t,
                            const std::vector<Eigen::Vector2d>& z,
                            const Eigen::Vector3d& sensor_pose, std::span<const int64_t> tags) {
  const auto model_it = std::find_if(config_.detectors.begin(), config_.detectors.end(),
                                     [&](const DetectorModel& d) { return d.name == detector; });
  if (model_it == config_.detectors.end())
    throw InvalidInput("unknown detector '" + detector + "'");
  if (!std::isfinite(t) || !sensor_pose.allFinite()) throw InvalidInput("non-finite time or pose");
  for (const auto& v : z) {
    if (!v.allFinite()) throw InvalidInput("non-finite detection");
  }
  if (!tags.empty() && tags.size() != z.size()) {
    throw InvalidInput("one tag per detection, or none");
  }
  const auto tag_of = [&](size_t j) { return tags.empty() ? int64_t{-1} : tags[j]; };
  const DetectorModel& model = *model_it;
  Predict(t);
  Drop(false);

  std::vector<Observation> observations(z.size());
  for (size_t j = 0; j < z.size(); ++j) {
    observations[j].model = model.model;
    observations[j].z = z[j];
    observations[j].noise = model.noise_std.cwiseAbs2().asDiagonal();
    observations[j].sensor = sensor_pose;
  }
  std::vector<std::vector<double>> d2(tracks_.size(), std::vector<double>(z.size(), 1e300));
  std::vector<std::vector<double>> likelihood(tracks_.size(), std::vector<double>(z.size(), 0.0));
  // A cheap Euclidean pre-gate: pairs farther apart than twice the gate radius of the position
  // uncertainty (track plus detection) cannot pass the Mahalanobis gate, so the (for UKF and
  // particles, costly) innovation is skipped for them.
  std::vector<Eigen::Vector2d> positions(z.size());
  std::vector<double> detection_var(z.size());
  for (size_t j = 0; j < z.size(); ++j) {
    positions[j] = ObservedPosition(observations[j]);
    detection_var[j] =
        model.model == ObservationModel::kPolar
            ? std::pow(model.noise_std(0), 2) + std::pow(z[j](0) * model.noise_std(1), 2)
            : model.noise_std.squaredNorm();
  }
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const TrackState x = tracks_[i]->filter->mean();
    const TrackCovariance p = tracks_[i]->filter->covariance();
    for (size_t j = 0; j < z.size(); ++j) {
      const double reach2 = 4.0 * gate_ * (p(0, 0) + p(2, 2) + detection_var[j]);
      if ((positions[j] - Eigen::Vector2d(x(0), x(2))).squaredNorm() > reach2) continue;
      Eigen::Vector2d nu;
      Eigen::Matrix2d s;
      tracks_[i]->filter->Innovation(observations[j], &nu, &s);
      d2[i][j] = Mahalanobis2(nu, s);
      likelihood[i][j] =
          std::exp(-0.5 * d2[i][j]) / (2 * M_PI * std::sqrt(std::max(s.determinant(), 1e-12)));
    }
  }
  const std::vector<int> track_of = model.association == Association::kNnJpda
                                        ? AssociateNnJpda(d2, likelihood, z.size())
                                        : AssociateNearest(d2, z.size());
  std::vector<std::pair<Eigen::Vector2d, int64_t>> unassociated;
  for (size_t j = 0; j < z.size(); ++j) {
    if (track_of[j] >= 0) {
      Track& track = *tracks_[static_cast<size_t>(track_of[j])];
      track.filter->Update(observations[j]);
      track.last_update = t;
      ++track.updates;
      track.points.push_back(Estimate(t, *track.filter, tag_of(j)));
      continue;
    }
    // A second detection of someone already tracked is a duplicate, not a new person.
    bool inside_a_gate = false;
    for (size_t i = 0; i < tracks_.size() && !inside_a_gate; ++i) inside_a_gate = d2[i][j] <= gate_;
    if (!inside_a_gate) unassociated.emplace_back(ObservedPosition(observations[j]), tag_of(j));
  }
  Initiate(model, t, unassociated);
}

std::vector<LiveTrack> PeopleTracker::live_tracks() const {
  std::vector<LiveTrack> out;
  for (const auto& t : tracks_) {
    out.push_back({t->id, t->filter->mean(), t->filter->covariance(), t->last_update, t->updates});
  }
  return out;
}

std::vector<FinishedTrack> PeopleTracker::TakeHistory(double min_span) {
  std::vector<FinishedTrack> out;
  for (auto& track : tracks_) {
    if (track->points.empty() || track->points.back().t - track->points.front().t < min_span) {
      continue;
    }
    out.push_back({track->id, std::move(track->points)});
    track->points.clear();
  }
  return out;
}

std::vector<FinishedTrack> PeopleTracker::TakeFinished(bool all) {
  if (all) Drop(true);
  std::vector<FinishedTrack> out = std::move(finished_);
  finished_.clear();
  return out;
}

}  // namespace cleanmap::perception
