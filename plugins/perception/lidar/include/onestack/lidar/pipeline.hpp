#pragma once
// The whole LiDAR pipeline of paper Sec. II-C for one vehicle: per sensor ground, range
// image and clusters; clusters to the odometry frame, merged across sensors, boxed and
// classified; tracked; dynamic tracks out as objects, the rest into the costmap.
#include <array>
#include <chrono>
#include <span>
#include <vector>

#include "onestack/lidar/clustering.hpp"
#include "onestack/lidar/costmap.hpp"
#include "onestack/lidar/gmphd.hpp"
#include "onestack/lidar/ground.hpp"
#include "onestack/lidar/lshape.hpp"

namespace onestack::lidar {

struct SensorSetup {
  SensorLayout layout;
  double x = 0, y = 0, z = 0, yaw = 0;  // mount in the vehicle frame
  GroundParams ground;
};

struct PipelineParams {
  ClusterParams clusters;
  BoxParams boxes;
  TrackerParams tracker;
  CostmapParams costmap;
  double merge_distance = 0.5;   // m: clusters of two sensors closer than this are one object
  double anchor_distance = 3.0;  // m: a detection this near a track is re-centred with the track's extent
  double costmap_ahead = 20;     // m: the costmap window's centre leads the ego by this along its heading
  double static_speed = 0.5;     // m/s: slower confirmed tracks (but pedestrians) are static: costmap only
  int moving_frames = 5;         // frames at or above static_speed before a track is dynamic
  int moving_frames_pedestrian = 2;  // the same for a track classified pedestrian
  int static_frames = 10;        // frames below it before a dynamic track is static again
  int coast_frames = 0;          // a dynamic track missed up to this many frames is still reported (2 was measured worse in the suite)
  double min_object_height = 0.3;// m: lower clusters (kerbs) are costmap only
  double max_object_length = 20; // m: longer clusters (walls, buildings) are costmap only
  // The ego's own body, as a box in the vehicle frame, is cut out of every scan.
  double ego_center_x = 0, ego_length = 0, ego_width = 0, ego_margin = 0.2;
};

// Where the vehicle was when a scan was taken (odometry frame).
struct ScanPose {
  double x = 0, y = 0, yaw = 0;
};

struct StageTimes {  // ms of the last frame
  double ground = 0, clusters = 0, objects = 0, tracks = 0, costmap = 0;
  double total() const { return ground + clusters + objects + tracks + costmap; }
};

class LidarPipeline {
 public:
  LidarPipeline(PipelineParams p, std::vector<SensorSetup> sensors);
  const std::vector<SensorSetup>& sensors() const { return sensors_; }
  // One frame: the ego pose in the odometry frame, each sensor's latest scan (empty: none),
  // dt since the last frame.
  // scan_poses (optional, one per sensor): the vehicle's pose at each scan's time; without
  // them every scan is placed at the ego pose. Non-finite points are dropped (counted).
  void process(double ego_x, double ego_y, double ego_yaw, double dt, std::span<const std::span<const Point>> scans,
               std::span<const ScanPose> scan_poses = {});
  std::size_t bad_points() const { return bad_points_; }  // non-finite points dropped so far
  const std::vector<Detection>& detections() const { return detections_; }
  // Confirmed tracks that move (with hysteresis; coasting up to coast_frames), and pedestrians that walked.
  const std::vector<const Track*>& dynamic_tracks() const { return dynamic_; }
  const GmPhdTracker& tracker() const { return tracker_; }
  const RollingCostmap& costmap() const { return costmap_; }
  const StageTimes& times() const { return times_; }
  void fill_objects(msgs::ObjectList& out) const;

 private:
  struct PerSensor {
    std::vector<Point> pts;  // the scan without the ego's body
    RangeImage image;
    std::vector<std::uint8_t> ground, skip_mark;
    std::vector<std::uint32_t> label;
    GroundSegmenter segmenter;
    Clusterer clusterer;
    std::size_t first_cluster = 0, clusters = 0;  // into clusters_
  };
  struct Cluster {
    std::size_t sensor = 0;
    std::uint32_t offset = 0, count = 0;  // into xy_
    double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300, z_min = 1e300, z_max = -1e300;
  };
  void anchor_to_tracks(double ego_x, double ego_y);
  void classify_motion();
  struct Motion {
    std::uint64_t label = 0;
    int fast = 0, slow = 0;
    bool dynamic = false, moved = false;
  };
  std::vector<Motion> motion_;
  std::vector<ScanPose> pose_of_scan_;
  std::size_t bad_points_ = 0;
  PipelineParams p_;
  std::vector<SensorSetup> sensors_;
  std::vector<PerSensor> per_;
  std::vector<Cluster> clusters_;
  std::vector<Vec2> xy_, merged_xy_;
  std::vector<std::uint32_t> cluster_parent_, cluster_fill_, cluster_of_detection_;
  std::vector<std::uint32_t> detection_of_cluster_, group_start_, group_members_, group_fill_;
  std::vector<Detection> detections_;
  std::vector<const Track*> dynamic_;
  std::vector<SensorRays> rays_;
  GmPhdTracker tracker_;
  RollingCostmap costmap_;
  StageTimes times_;
};

}  // namespace onestack::lidar
