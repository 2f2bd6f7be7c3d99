#include "onestack/lidar/gmphd.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace onestack::lidar {

GmPhdTracker::GmPhdTracker(TrackerParams p) : p_(p) {
  if (!(p_.p_survival > 0 && p_.p_survival <= 1 && p_.p_detection > 0 && p_.p_detection < 1))
    throw std::invalid_argument("tracker: need 0 < p_survival <= 1 and 0 < p_detection < 1");
  if (!(p_.sigma_position > 0 && p_.sigma_accel >= 0 && p_.clutter_density > 0 && p_.max_components >= 1))
    throw std::invalid_argument("tracker: need sigma_position > 0, sigma_accel >= 0, clutter_density > 0, max_components >= 1");
  // Room for the mixture, its children and the tracks up front: a warm frame allocates nothing.
  const auto room = static_cast<std::size_t>(p_.max_components) * 4 + 512;
  comps_.reserve(room), next_.reserve(room), merged_.reserve(room), used_.reserve(room);
  tracks_.reserve(room), best_w_.reserve(room), best_label_.reserve(room);
}

void GmPhdTracker::reset() {
  comps_.clear();
  tracks_.clear();
  next_label_ = 1;
}

double GmPhdTracker::expected_count() const {
  double s = 0;
  for (const auto& c : comps_) s += c.w;
  return s;
}

void GmPhdTracker::shift(std::uint64_t label, double dx, double dy) {
  for (auto& c : comps_)
    if (c.label == label) c.m[0] += dx, c.m[1] += dy;
  if (Track* t = track_of(label)) t->x[0] += dx, t->x[1] += dy;
}

Track* GmPhdTracker::track_of(std::uint64_t label) {
  for (auto& t : tracks_)
    if (t.label == label) return &t;
  return nullptr;
}

void GmPhdTracker::step(double dt, std::span<const Detection> z) {
  for (auto& t : tracks_) t.reacquired = false;
  // 1. Predict.
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  const double q = p_.sigma_accel * p_.sigma_accel;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = Q(1, 1) = q * dt * dt * dt * dt / 4;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = q * dt * dt * dt / 2;
  Q(2, 2) = Q(3, 3) = q * dt * dt;
  for (auto& c : comps_) {
    c.w *= p_.p_survival;
    c.m = F * c.m;
    c.P = F * c.P * F.transpose() + Q;
  }
  // 2. Update: a missed-detection copy of each component, and one child per detection.
  const double r = p_.sigma_position * p_.sigma_position;
  next_.clear();
  for (const auto& c : comps_) next_.push_back({(1 - p_.p_detection) * c.w, c.m, c.P, c.label});
  best_w_.assign(z.size(), 0);
  best_label_.assign(z.size(), 0);
  const std::size_t n = comps_.size();
  for (std::size_t k = 0; k < z.size(); ++k) {
    const std::size_t first = next_.size();
    double sum = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const auto& c = comps_[j];
      Eigen::Matrix2d S = c.P.topLeftCorner<2, 2>();
      S(0, 0) += r, S(1, 1) += r;
      const Eigen::Vector2d d(z[k].x - c.m[0], z[k].y - c.m[1]);
      if (d.squaredNorm() > p_.gate * S.trace()) continue;  // d'S^-1 d >= |d|^2 / trace(S): outside the gate
      const Eigen::Matrix2d Si = S.inverse();
      const double m2 = d.dot(Si * d);
      if (m2 > p_.gate) continue;
      const double like = std::exp(-0.5 * m2) / (2 * std::numbers::pi * std::sqrt(S.determinant()));
      const Eigen::Matrix<double, 4, 2> K = c.P.leftCols<2>() * Si;
      Component child{p_.p_detection * c.w * like, c.m + K * d, c.P - K * c.P.topRows<2>(), c.label};
      child.P = 0.5 * (child.P + child.P.transpose());
      sum += child.w;
      next_.push_back(child);
    }
    for (std::size_t i = first; i < next_.size(); ++i) {
      next_[i].w /= p_.clutter_density + sum;
      if (next_[i].w > best_w_[k]) best_w_[k] = next_[i].w, best_label_[k] = next_[i].label;
    }
    // Birth where the mixture does not explain the detection: at the detection, at rest,
    // with a wide velocity prior.
    if (best_w_[k] < p_.birth_threshold) {
      // A confirmed track the mixture lost (its box jumped: a merge, a split, a new view)
      // near where it should be now: re-acquire it with its label and velocity rather than
      // start a new one at rest.
      Track* re = nullptr;
      double best_d = p_.reacquire_distance;
      for (auto& t : tracks_) {
        if (!t.confirmed || t.reacquired) continue;
        const double ahead = dt * (t.misses + 1);
        const double d = std::hypot(z[k].x - (t.x[0] + t.x[2] * ahead), z[k].y - (t.x[1] + t.x[3] * ahead));
        if (d < best_d) best_d = d, re = &t;
      }
      if (re && re->label != 0) {
        bool explains_other = false;  // the track already explains another detection of this cycle
        for (std::size_t q = 0; q < k; ++q) explains_other |= best_label_[q] == re->label;
        if (!explains_other) {
          Eigen::Vector4d m(z[k].x, z[k].y, re->x[2], re->x[3]);
          Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
          P(0, 0) = P(1, 1) = r;
          P(2, 2) = P(3, 3) = p_.reacquire_sigma_velocity * p_.reacquire_sigma_velocity;
          next_.push_back({p_.reacquire_weight, m, P, re->label});
          best_label_[k] = re->label;
          re->reacquired = true;
          continue;
        }
      }
      Eigen::Vector4d m(z[k].x, z[k].y, 0, 0);
      Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
      P(0, 0) = P(1, 1) = r;
      P(2, 2) = P(3, 3) = p_.birth_sigma_velocity * p_.birth_sigma_velocity;
      const std::uint64_t label = next_label_++;
      next_.push_back({p_.birth_weight, m, P, label});
      best_label_[k] = label;
      Track t;
      t.label = label;
      t.born = true;  // its detection counts as the first hit
      tracks_.push_back(t);
    }
  }
  comps_.swap(next_);
  prune_and_merge();
  // 3. Extraction: per label, its heaviest component if above the threshold.
  for (auto& t : tracks_) t.weight = 0;
  for (const auto& c : comps_) {
    Track* t = track_of(c.label);
    if (!t) continue;
    if (c.w > t->weight) t->weight = c.w, t->x = c.m, t->P = c.P;
  }
  // Shape, class and heading from the detection each label explains best.
  used_.assign(tracks_.size(), 0);
  for (std::size_t k = 0; k < z.size(); ++k) {
    Track* t = track_of(best_label_[k]);
    if (!t) continue;
    const Box& b = z[k].box;
    const double a = t->hits == 0 ? 1.0 : p_.smoothing;
    // Which side of the box runs along the object: with a known heading (the track moved, or
    // its box is clearly long) the side nearer that heading; else the longer side.
    const bool on_e1 = t->heading_known ? std::abs(std::cos(t->heading - b.yaw)) >= std::abs(std::sin(t->heading - b.yaw))
                                        : b.length >= b.width;
    const double lon = on_e1 ? b.length : b.width, lat = on_e1 ? b.width : b.length;
    // A box sees only the visible sides: the extent takes a larger box at once and decays
    // towards a smaller one.
    t->length = std::max(lon, (1 - a) * t->length + a * lon);
    t->width = std::max(lat, (1 - a) * t->width + a * lat);
    t->height = (1 - a) * t->height + a * (b.z_max - b.z_min);
    t->z = (1 - a) * t->z + a * z[k].z;
    if (z[k].class_confidence >= t->class_confidence || t->cls == msgs::ObjectClass::kUnknown)
      t->cls = z[k].cls, t->class_confidence = z[k].class_confidence;
    // Heading from the box while the track does not move: the along-side's direction, the
    // one of its two senses nearer the old heading (a box has a quarter-turn ambiguity).
    double yaw = on_e1 ? b.yaw : b.yaw + std::numbers::pi / 2;
    if (t->hits > 0) {
      double best = yaw, err = 1e9;
      for (int k2 = 0; k2 < 2; ++k2) {
        const double cand = yaw + k2 * std::numbers::pi;
        const double e = std::abs(std::remainder(cand - t->heading, 2 * std::numbers::pi));
        if (e < err) err = e, best = cand;
      }
      yaw = best;
    }
    t->heading = std::remainder(yaw, 2 * std::numbers::pi);
    if (t->length >= p_.long_ratio * t->width && t->length >= p_.long_min) t->heading_known = true;
    used_[static_cast<std::size_t>(t - tracks_.data())] = 1;
  }
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    ++t.age;
    if ((t.weight > p_.extract_threshold || t.born) && used_[i]) {
      ++t.hits;
      t.misses = 0;
    } else {
      ++t.misses;
    }
    t.born = false;
    if (t.hits >= p_.confirm_hits) t.confirmed = true;
    if (t.speed() > p_.heading_speed) t.heading = std::atan2(t.x[3], t.x[2]), t.heading_known = true;
  }
  // Track management: drop labels unseen for max_misses cycles, with their components.
  std::erase_if(tracks_, [&](const Track& t) { return t.misses > p_.max_misses || (!t.confirmed && t.misses > 1); });
  std::erase_if(comps_, [&](const Component& c) { return track_of(c.label) == nullptr; });
}

void GmPhdTracker::prune_and_merge() {
  std::erase_if(comps_, [&](const Component& c) { return c.w < p_.prune_threshold; });
  std::sort(comps_.begin(), comps_.end(), [](const Component& a, const Component& b) {
    return a.w != b.w ? a.w > b.w : a.label < b.label;  // deterministic order
  });
  merged_.clear();
  used_.assign(comps_.size(), 0);
  for (std::size_t i = 0; i < comps_.size(); ++i) {
    if (used_[i]) continue;
    // The heaviest remaining component and everything within U of it (the candidate's P).
    double w = 0;
    Eigen::Vector4d m = Eigen::Vector4d::Zero();
    for (std::size_t l = i; l < comps_.size(); ++l) {
      if (used_[l]) continue;
      const Eigen::Vector4d d = comps_[l].m - comps_[i].m;
      // d'P^-1 d >= |d|^2 / trace(P): far components are skipped before the solve
      if (l != i && (d.squaredNorm() > p_.merge_distance * comps_[l].P.trace() || d.dot(comps_[l].P.ldlt().solve(d)) > p_.merge_distance)) continue;
      used_[l] = 2;
      w += comps_[l].w;
      m += comps_[l].w * comps_[l].m;
    }
    m /= w;
    Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
    for (std::size_t l = i; l < comps_.size(); ++l) {
      if (used_[l] != 2) continue;
      used_[l] = 1;
      const Eigen::Vector4d d = m - comps_[l].m;
      P += comps_[l].w * (comps_[l].P + d * d.transpose());
    }
    merged_.push_back({w, m, P / w, comps_[i].label});
    if (static_cast<int>(merged_.size()) >= p_.max_components) break;
  }
  comps_.swap(merged_);
}

}  // namespace onestack::lidar
