#pragma once
// The judge's check of the perception stage against the simulator's ground truth (not a
// nuPlan metric; reported in result.json and the report): per 0.1 s frame, the actors
// a vehicle LiDAR could see (in range, a line of sight from a mount) against the reported
// objects. Moving actors should be objects: OSPA (Schuhmacher et al. 2008), id switches,
// latency from first visible to first matched, and tracks lost while the actor stays
// visible. Standing actors should be in the costmap (a lethal cell in their box) or objects.
#include <cstdint>
#include <string>
#include <vector>

namespace onestack::sim::judge {

struct TruthSample {
  std::uint64_t id = 0;
  double x = 0, y = 0, speed = 0;
  bool visible = false;         // in range and seen from a LiDAR mount
  bool in_costmap = false;      // a lethal costmap cell inside its box
};
struct SeenSample {
  std::uint64_t id = 0;
  double x = 0, y = 0;
};
struct PerceptionSample {
  double t = 0;
  double ego_x = 0, ego_y = 0;
  std::vector<TruthSample> truth;
  std::vector<SeenSample> seen;
};

struct PerceptionParams {
  double range = 40;         // m: actors farther from the ego are not judged
  double moving_speed = 1.0; // m/s: faster actors must be objects
  double standing_speed = 0.2;  // m/s: slower ones must be in the costmap (or objects)
  double gate = 3.0;         // m: a reported object within this of an actor matches it
  double ospa_c = 5, ospa_p = 1;
  int lost_frames = 3;       // a matched actor unmatched this many frames in a row while visible: lost
  double settle_s = 1.0;     // s after the first sighting before losses count (birth and confirmation)
};

// One judged event, for finding out why a track went: where the actor was and how far the
// nearest reported object was at that frame.
struct PerceptionEvent {
  double t = 0;
  std::string kind;        // "lost" or "id_switch"
  std::uint64_t actor = 0;
  double x = 0, y = 0;     // the actor's position
  double nearest_m = -1;   // distance to the nearest reported object, -1 if none
  std::uint64_t from_track = 0, to_track = 0;  // id_switch: the tracks before and after
};

struct PerceptionResult {
  bool evaluated = false;
  std::size_t frames = 0, moving_actors = 0;
  double ospa_mean = 0, ospa_max = 0;  // over frames with a judged moving actor or an unmatched object
  int id_switches = 0, lost_tracks = 0;
  double latency_mean_s = 0, latency_max_s = 0;
  int never_matched = 0;  // moving actors visible >= settle_s and never matched
  double standing_covered = 1;  // share of standing-visible frames covered (costmap or object)
  double false_objects_per_frame = 0;  // reported objects matching no actor
  std::vector<PerceptionEvent> events;  // lost tracks and id switches in time order
};

PerceptionResult evaluate_perception(const std::vector<PerceptionSample>& samples, const PerceptionParams& p);

}  // namespace onestack::sim::judge
