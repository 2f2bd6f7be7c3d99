#pragma once
// Perception stage (paper Sec. II-C): point clouds of every LiDAR in, the static
// environment as an occupancy grid and the dynamic objects out.
#include <string>
#include <vector>

#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/sensors.hpp"
#include "onestack/stages/stage_component.hpp"

namespace onestack::stages {

struct PerceptionInputs {
  runtime::Time now{0};
  std::shared_ptr<const msgs::Pose> pose;
  std::vector<std::shared_ptr<const msgs::PointCloud>> clouds;  // latest per sensor (null if none yet)
};

struct PerceptionOutputs {
  msgs::ObjectList* objects = nullptr;     // fill and set publish_objects
  msgs::OccupancyGrid* costmap = nullptr;  // fill and set publish_costmap
  bool publish_objects = false;
  bool publish_costmap = false;
};

template <class Impl>
class PerceptionComponent;

class PerceptionStage : public Stage {
 public:
  static constexpr const char* kStageName = "perception";
  template <class Impl>
  using ComponentFor = PerceptionComponent<Impl>;
  // The outputs point into loaned messages; write what this step produces.
  virtual void perceive(const PerceptionInputs& in, PerceptionOutputs& out) = 0;
};

template <class Impl>
class PerceptionComponent final : public StageAdapterBase<Impl> {
 public:
  static runtime::ParamSchema schema() {
    runtime::ParamSchema s = runtime::schema_of<Impl>();
    s.add_int("lidar_count", 1, "", "number of LiDAR inputs sensors/lidar/0..N-1", 0, 32);
    return s;
  }
  void configure(runtime::Context& ctx) override {
    const auto n = ctx.params().get_int("lidar_count");
    for (std::int64_t i = 0; i < n; ++i)
      clouds_.push_back(ctx.reader<msgs::PointCloud>(topics::kLidarPrefix + std::to_string(i)));
    pose_ = this->template input<msgs::Pose>(ctx, topics::kPose);
    objects_ = ctx.writer<msgs::ObjectList>(topics::kObjects, {.pool_slots = 4});
    costmap_ = ctx.writer<msgs::OccupancyGrid>(topics::kCostmap, {.pool_slots = 4});
    this->configure_impl(ctx, runtime::Trigger::periodic(10));
  }
  void step() override {
    in_.now = this->ctx_->now();
    in_.pose = pose_->latest();
    in_.clouds.clear();
    for (auto* r : clouds_) in_.clouds.push_back(r->latest());
    auto objects = objects_.loan();
    auto costmap = costmap_.loan();
    if (!objects || !costmap) {
      this->ctx_->status().warn("output pools exhausted; readers hold every slot");
      return;
    }
    objects->objects.clear();
    PerceptionOutputs out{objects.get(), costmap.get(), false, false};
    this->impl_.perceive(in_, out);
    if (out.publish_objects) {
      objects->stamp = in_.now;
      objects_.publish(std::move(objects));
    }
    if (out.publish_costmap) {
      costmap->stamp = in_.now;
      costmap_.publish(std::move(costmap));
    }
  }

 private:
  std::vector<runtime::Reader<msgs::PointCloud>*> clouds_;
  runtime::Reader<msgs::Pose>* pose_ = nullptr;
  runtime::Writer<msgs::ObjectList> objects_;
  runtime::Writer<msgs::OccupancyGrid> costmap_;
  PerceptionInputs in_;
};

}  // namespace onestack::stages
