// The perception stage on the LiDAR pipeline (paper Sec. II-C): every LiDAR of the
// vehicle file in, tracked dynamic objects and the costmap out.
#include <cmath>
#include <numbers>
#include <optional>

#include "onestack/lidar/pipeline.hpp"
#include "onestack/stages/perception_stage.hpp"
#include "onestack/vehicles/vehicle.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;
using namespace onestack::lidar;

// The range image of a vehicle-file LiDAR: one row per layer (lowest first, as the
// simulator numbers them), one column per resolution step over the field of view.
SensorSetup setup_of(const vehicles::SensorMount& m, const std::string& file) {
  // The pipeline works in each sensor's gravity-aligned frame.
  if (std::abs(m.roll) > 1e-9 || std::abs(m.pitch) > 1e-9)
    throw std::invalid_argument("lidar_perception: " + file + ": sensor '" + m.name +
                                "' has roll or pitch; the LiDAR pipeline takes level mounts (yaw only)");
  if (m.layers < 1 || !(m.resolution > 0) || !(m.hfov > 0))
    throw std::invalid_argument("lidar_perception: " + file + ": sensor '" + m.name + "' needs layers, a resolution and a field of view");
  SensorSetup s;
  s.layout.name = m.name;
  s.layout.rows = std::max(1, m.layers);
  s.layout.cols = std::max(1, static_cast<int>(std::lround(m.hfov / m.resolution)));
  s.layout.az_step = m.hfov / s.layout.cols;
  s.layout.az_min = -m.hfov / 2 + s.layout.az_step / 2;
  s.layout.wraps = m.hfov >= 2 * std::numbers::pi - 1e-6;
  s.layout.height = m.z;
  s.layout.max_range = m.range;
  for (int l = 0; l < s.layout.rows; ++l)
    s.layout.ring_elevation.push_back(s.layout.rows == 1 ? 0 : m.vfov_min + (m.vfov_max - m.vfov_min) * l / (s.layout.rows - 1));
  s.x = m.x, s.y = m.y, s.z = m.z, s.yaw = m.yaw;
  s.ground.sensor_height = m.z;
  s.ground.max_range = std::max(s.ground.min_range + 1, m.range);
  return s;
}

class LidarPerception final : public stages::PerceptionStage {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("vehicle", "", "vehicle file: its LiDARs (mounts, layers, field of view) and its footprint")
        .add_double("merge_distance", 0.5, "m", "clusters of two sensors closer than this are one object", 0, 5)
        .add_double("static_speed", 0.5, "m/s", "confirmed tracks slower than this (but pedestrians) are static: costmap only", 0, 20)
        .add_int("moving_frames", 5, "", "frames at or above static_speed before a track is dynamic", 1, 100)
        .add_int("static_frames", 10, "", "frames below static_speed before a dynamic track is static again", 1, 100)
        .add_double("min_object_height", 0.3, "m", "lower clusters (kerbs) are costmap only", 0, 5)
        .add_double("max_object_length", 20, "m", "longer clusters (walls) are costmap only", 1, 200)
        .add_double("cluster_distance", 0.2, "m", "clustering: d_min of the distance gate", 0.01, 5)
        .add_double("p_detection", 0.9, "", "tracker: detection probability", 0.05, 0.999)
        .add_double("sigma_accel", 2.0, "m/s^2", "tracker: process noise", 0, 20)
        .add_int("confirm_hits", 3, "", "tracker: extractions before a track is reported", 1, 50)
        .add_int("max_misses", 5, "", "tracker: cycles without extraction before a track is dropped", 0, 100)
        .add_double("costmap_resolution", 0.2, "m", "costmap cell size", 0.05, 2)
        .add_double("costmap_size", 120, "m", "side of the rolling costmap window", 5, 400)
        .add_double("costmap_ahead", 20, "m", "the window's centre leads the ego by this along its heading", -200, 200)
        .add_double("max_scan_age", 0.25, "s", "older scans are ignored", 0.01, 10)
        .add_bool("compensate_scan_time", false,
                  "place each scan at the vehicle pose of its own time (pose extrapolated with its speed); off: at the latest pose");
    return s;
  }
  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    const std::string file = p.get_string("vehicle");
    if (file.empty()) throw std::invalid_argument("lidar_perception: 'vehicle' names no vehicle file (its LiDARs are the inputs)");
    const auto v = vehicles::VehicleDescription::load(ctx.resolve_path(file));
    std::vector<SensorSetup> sensors;
    for (const auto& m : v.sensors)
      if (m.type == "lidar") sensors.push_back(setup_of(m, file)), names_.push_back(m.name);
    if (sensors.empty()) throw std::invalid_argument("lidar_perception: " + file + " has no LiDAR");
    const auto count = static_cast<std::size_t>(p.get_int("lidar_count"));
    if (sensors.size() != count)
      throw std::invalid_argument("lidar_perception: lidar_count is " + std::to_string(count) + " but " + file + " has " +
                                  std::to_string(sensors.size()) + " LiDARs");
    PipelineParams pp;
    pp.merge_distance = p.get_double("merge_distance");
    pp.static_speed = p.get_double("static_speed");
    pp.moving_frames = static_cast<int>(p.get_int("moving_frames"));
    pp.static_frames = static_cast<int>(p.get_int("static_frames"));
    pp.min_object_height = p.get_double("min_object_height");
    pp.max_object_length = p.get_double("max_object_length");
    pp.clusters.d_min = p.get_double("cluster_distance");
    pp.tracker.p_detection = p.get_double("p_detection");
    pp.tracker.sigma_accel = p.get_double("sigma_accel");
    pp.tracker.confirm_hits = static_cast<int>(p.get_int("confirm_hits"));
    pp.tracker.max_misses = static_cast<int>(p.get_int("max_misses"));
    pp.costmap.resolution = p.get_double("costmap_resolution");
    pp.costmap.size = p.get_double("costmap_size");
    pp.costmap_ahead = p.get_double("costmap_ahead");
    pp.costmap.inscribed_radius = v.width / 2;
    pp.costmap.circumscribed_radius = std::hypot(v.length / 2, v.width / 2);
    pp.costmap.inflation_radius = pp.costmap.circumscribed_radius + pp.costmap.resolution;
    pp.ego_center_x = v.reference_to_center();
    pp.ego_length = v.length;
    pp.ego_width = v.width;
    max_age_ = p.get_double("max_scan_age");
    compensate_ = p.get_bool("compensate_scan_time");
    pipeline_.emplace(pp, std::move(sensors));
    scans_.resize(count);
    poses_.resize(count);
  }
  void perceive(const stages::PerceptionInputs& in, stages::PerceptionOutputs& out) override {
    if (!in.pose) return;
    const auto& pose = in.pose->pose;
    const double yaw = pose.orientation.yaw();
    if (!std::isfinite(pose.position.x) || !std::isfinite(pose.position.y) || !std::isfinite(yaw)) {
      ctx_->status().warn("localization/pose is not finite: frame skipped");
      return;
    }
    const double now = rt::to_seconds(in.now), pose_t = rt::to_seconds(in.pose->stamp);
    const double v = std::isfinite(in.pose->linear_velocity.x) ? in.pose->linear_velocity.x : 0;
    const double w = std::isfinite(in.pose->angular_velocity.z) ? in.pose->angular_velocity.z : 0;
    stale_.clear();
    for (std::size_t k = 0; k < scans_.size(); ++k) {
      const auto& c = k < in.clouds.size() ? in.clouds[k] : nullptr;
      const bool fresh = c && now - rt::to_seconds(c->stamp) <= max_age_;
      scans_[k] = fresh ? std::span<const Point>(c->points) : std::span<const Point>();
      if (!fresh) stale_ += (stale_.empty() ? "" : ", ") + names_[k];
      if (!compensate_) continue;
      // the vehicle at the scan's time, from the pose and its velocity
      const double dt = fresh ? rt::to_seconds(c->stamp) - pose_t : 0;
      const double yaw_k = yaw + w * dt, mid = yaw + 0.5 * w * dt;
      poses_[k] = {pose.position.x + v * std::cos(mid) * dt, pose.position.y + v * std::sin(mid) * dt, yaw_k};
    }
    const double dt = last_ ? std::max(1e-3, now - *last_) : 0.1;
    last_ = now;
    pipeline_->process(pose.position.x, pose.position.y, yaw, dt, scans_, compensate_ ? std::span<const ScanPose>(poses_) : std::span<const ScanPose>());
    pipeline_->fill_objects(*out.objects);
    pipeline_->costmap().to_message(*out.costmap);
    out.publish_objects = out.publish_costmap = true;
    const double ms = pipeline_->times().total();
    if (++frames_ > 5) sum_ms_ += ms, max_ms_ = std::max(max_ms_, ms);  // after the warm-up
    const double mean = frames_ > 5 ? sum_ms_ / static_cast<double>(frames_ - 5) : 0;
    const bool degraded = !stale_.empty() || pipeline_->bad_points() > 0;
    ctx_->status().report(degraded ? rt::Level::kWarn : rt::Level::kOk,
                          stale_.empty() ? "lidar pipeline" : "no recent scan from " + stale_,
                          {{"detections", std::to_string(pipeline_->detections().size())},
                           {"objects", std::to_string(out.objects->objects.size())},
                           {"lethal_cells", std::to_string(pipeline_->costmap().lethal_cells())},
                           {"frame_ms", std::to_string(ms)},
                           {"frame_ms_mean", std::to_string(mean)},
                           {"frame_ms_max", std::to_string(max_ms_)},
                           {"non_finite_points", std::to_string(pipeline_->bad_points())}});
  }

 private:
  rt::Context* ctx_ = nullptr;
  std::optional<LidarPipeline> pipeline_;
  std::vector<std::span<const Point>> scans_;
  std::vector<ScanPose> poses_;
  std::vector<std::string> names_;
  std::string stale_;
  std::optional<double> last_;
  double max_age_ = 0.25;
  bool compensate_ = false;
  std::size_t frames_ = 0;
  double sum_ms_ = 0, max_ms_ = 0;
};

}  // namespace onestack::plugins

ONESTACK_PLUGIN("lidar_perception",
                ONESTACK_STAGE(onestack::plugins::LidarPerception, "lidar_perception",
                               "LiDAR ground, range-image clusters, L-shape boxes, GM-PHD tracks, clearing costmap"))
