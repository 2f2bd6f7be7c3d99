#pragma once
// Mission stage (paper Sec. II-D): accepts only compliant mission requests, keeps local
// routing continuous, supports appending goals, and publishes route and status.
#include <array>
#include <optional>
#include <vector>

#include "onestack/msgs/planning.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/stages/stage_component.hpp"

namespace onestack::stages {

struct MissionInputs {
  runtime::Time now{0};
  std::vector<std::shared_ptr<const msgs::MissionRequest>> requests;  // new since last step
  std::shared_ptr<const msgs::Pose> pose;
};

// What a step changed: set_route() / set_status() / set_trip() publish it, statuses and
// trip events in the order they were set (a refusal and the running mission's progress in
// one step both go out). The adapter keeps this between steps, so a status is copied into
// storage that already has its size (no allocation for the periodic progress status); it
// clears the counts before each step. Past kMax entries in one step, the last is replaced.
struct MissionOutputs {
  static constexpr std::size_t kMax = 48;  // above the request queue's 32: each request's answer, then progress
  bool route_changed = false;
  msgs::Route route;
  std::array<msgs::MissionStatus, kMax> statuses;
  std::size_t status_count = 0;
  std::array<msgs::TripEvent, kMax> trips;
  std::size_t trip_count = 0;
  void set_route(const msgs::Route& r) {
    route = r;
    route_changed = true;
  }
  void set_status(const msgs::MissionStatus& s) { statuses[status_count < kMax ? status_count++ : kMax - 1] = s; }
  void set_trip(const msgs::TripEvent& t) { trips[trip_count < kMax ? trip_count++ : kMax - 1] = t; }
};

template <class Impl>
class MissionComponent;

class MissionStage : public Stage {
 public:
  static constexpr const char* kStageName = "mission";
  template <class Impl>
  using ComponentFor = MissionComponent<Impl>;
  // Handles new requests and progress; what changed goes into `out` (set_route, set_status).
  virtual void update(const MissionInputs& in, MissionOutputs& out) = 0;
};

template <class Impl>
class MissionComponent final : public StageAdapterBase<Impl> {
 public:
  void configure(runtime::Context& ctx) override {
    requests_ = this->template input<msgs::MissionRequest>(ctx, topics::kMissionRequest);
    pose_ = this->template input<msgs::Pose>(ctx, topics::kPose);
    route_ = ctx.writer<msgs::Route>(topics::kRoute, {.latched = true});
    status_ = ctx.writer<msgs::MissionStatus>(topics::kMissionStatus, {.latched = true});
    trip_ = ctx.writer<msgs::TripEvent>(topics::kTrip, {.latched = true});
    // Room for ids and reasons up front: a status (sent about every 10 m) never allocates.
    const auto room = [](msgs::MissionStatus& s) {
      s.mission_id.reserve(kIdReserve);
      s.reason.reserve(kReasonReserve);
    };
    status_.prepare(room);
    for (auto& st : out_.statuses) room(st);
    const auto trip_room = [](msgs::TripEvent& t) {
      t.mission_id.reserve(kIdReserve);
      t.reason.reserve(kReasonReserve);
    };
    trip_.prepare(trip_room);
    for (auto& t : out_.trips) trip_room(t);
    this->configure_impl(ctx, runtime::Trigger::periodic(5));
  }
  void step() override {
    in_.now = this->ctx_->now();
    in_.requests.clear();
    while (auto r = requests_->take()) in_.requests.push_back(std::move(r));
    in_.pose = pose_->latest();
    out_.route_changed = false;
    out_.status_count = out_.trip_count = 0;
    this->impl_.update(in_, out_);
    if (out_.route_changed) publish_copy(route_, out_.route);
    for (std::size_t i = 0; i < out_.trip_count; ++i) publish_copy(trip_, out_.trips[i]);
    for (std::size_t i = 0; i < out_.status_count; ++i) publish_copy(status_, out_.statuses[i]);
  }

 private:
  runtime::Reader<msgs::MissionRequest>* requests_ = nullptr;
  runtime::Reader<msgs::Pose>* pose_ = nullptr;
  runtime::Writer<msgs::Route> route_;
  runtime::Writer<msgs::MissionStatus> status_;
  runtime::Writer<msgs::TripEvent> trip_;
  static constexpr std::size_t kIdReserve = 64, kReasonReserve = 160;
  MissionInputs in_;
  MissionOutputs out_;

  // Copies into a loaned slot (its storage reused); a fresh message when the pool is out.
  template <class T>
  void publish_copy(runtime::Writer<T>& w, const T& value) {
    if (auto l = w.loan()) {
      *l = value;
      l->stamp = in_.now;
      w.publish(std::move(l));
    } else {
      T copy = value;
      copy.stamp = in_.now;
      w.publish(std::move(copy));
    }
  }
};

}  // namespace onestack::stages
