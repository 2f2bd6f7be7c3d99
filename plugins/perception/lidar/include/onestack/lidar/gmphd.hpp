#pragma once
// Labelled Gaussian-mixture PHD tracking (Vo & Ma 2006; labels and track management after
// Clark, Panta & Vo): a constant-velocity model on [x, y, vx, vy], box centres as
// measurements, birth driven by detections the mixture does not explain. Children inherit
// their parent's label, merged components keep the heaviest member's label; a label is a
// confirmed track after `confirm_hits` extractions and is dropped after `max_misses`
// cycles without one. Extent, heading and class are smoothed per label.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "onestack/lidar/lshape.hpp"
#include "onestack/msgs/environment.hpp"

namespace onestack::lidar {

struct Detection {
  double x = 0, y = 0;  // box centre, odometry frame
  Box box;              // in the odometry frame
  double z = 0;         // box centre height
  msgs::ObjectClass cls = msgs::ObjectClass::kUnknown;
  double class_confidence = 0;
};

struct TrackerParams {
  double p_survival = 0.99, p_detection = 0.9;
  double clutter_density = 1e-4;   // false detections per m^2 (kappa)
  double sigma_accel = 2.0;        // m/s^2, white-acceleration process noise
  double sigma_position = 0.3;     // m, measurement noise of a box centre
  double birth_weight = 0.1;
  double birth_sigma_velocity = 4.0;  // m/s
  double birth_threshold = 0.5;    // a detection explained by less weight than this gives birth
  double reacquire_distance = 3.0; // m: ... unless a confirmed track predicted this near takes it back
  double reacquire_weight = 0.6, reacquire_sigma_velocity = 1.5;
  double gate = 16.0;              // squared Mahalanobis distance beyond which a component ignores a detection
  double prune_threshold = 1e-5;   // T
  double merge_distance = 4.0;     // U
  int max_components = 100;        // J_max (Vo & Ma). 1000 was measured worse in the suite; beyond ~100 detections newborns are pruned
  double extract_threshold = 0.5;
  int confirm_hits = 3, max_misses = 5;
  double heading_speed = 1.0;      // m/s: faster tracks take the heading of their velocity
  double smoothing = 0.3;          // weight of a new box on the smoothed extent
  double long_ratio = 1.5, long_min = 2.5;  // a track at least this much longer than wide (and this long, m) knows its heading axis
};

struct Track {
  std::uint64_t label = 0;
  Eigen::Vector4d x = Eigen::Vector4d::Zero();  // x, y, vx, vy
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
  double weight = 0;
  double length = 0, width = 0, height = 0, z = 0, heading = 0;
  msgs::ObjectClass cls = msgs::ObjectClass::kUnknown;
  double class_confidence = 0;
  int hits = 0, misses = 0, age = 0;
  bool confirmed = false;
  bool born = false;  // born in this cycle
  bool reacquired = false;  // taken back by a detection in this cycle
  bool heading_known = false;  // moved, or clearly long: the heading axis is not a guess
  double speed() const { return std::hypot(x[2], x[3]); }
};

class GmPhdTracker {
 public:
  explicit GmPhdTracker(TrackerParams p = {});
  const TrackerParams& params() const { return p_; }
  // One cycle: predict by dt (s), update with the detections, prune, merge, extract.
  void step(double dt, std::span<const Detection> detections);
  // Every label currently extracted or coasting (confirmed or not).
  const std::vector<Track>& tracks() const { return tracks_; }
  // Per detection of the last step: the label that explains it best (a birth's own label).
  const std::vector<std::uint64_t>& detection_labels() const { return best_label_; }
  double expected_count() const;  // sum of the weights
  // Moves every component of a label (and its track) by (dx, dy): re-centring, not motion.
  void shift(std::uint64_t label, double dx, double dy);
  std::size_t components() const { return comps_.size(); }
  void reset();

 private:
  struct Component {
    double w;
    Eigen::Vector4d m;
    Eigen::Matrix4d P;
    std::uint64_t label;
  };
  void prune_and_merge();
  Track* track_of(std::uint64_t label);
  TrackerParams p_;
  std::vector<Component> comps_, next_, merged_;
  std::vector<Track> tracks_;
  std::vector<double> best_w_;
  std::vector<std::uint64_t> best_label_;
  std::vector<std::uint8_t> used_;
  std::uint64_t next_label_ = 1;
};

}  // namespace onestack::lidar
