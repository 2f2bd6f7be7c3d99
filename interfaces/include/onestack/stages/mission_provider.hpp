#pragma once
// Mission providers (paper Sec. II-D; docs/mission.md): bring mission requests in from
// outside the stack (a fleet server, a tablet, a test) and report the mission status back.
// A provider implements one method; the adapter reads every `mission/status` the mission
// stage publishes, in order, and publishes the requests the provider hands out on
// `mission/request`.
#include <memory>
#include <vector>

#include "onestack/msgs/planning.hpp"
#include "onestack/stages/stage_component.hpp"

namespace onestack::stages {

struct ProviderInputs {
  runtime::Time now{0};
  std::vector<std::shared_ptr<const msgs::MissionStatus>> statuses;  // new since last step, oldest first
};

struct ProviderOutputs {
  std::vector<msgs::MissionRequest> requests;  // published in this order
};

template <class Impl>
class MissionProviderComponent;

class MissionProviderStage : public Stage {
 public:
  static constexpr const char* kStageName = "mission_provider";
  template <class Impl>
  using ComponentFor = MissionProviderComponent<Impl>;
  virtual void exchange(const ProviderInputs& in, ProviderOutputs& out) = 0;
};

template <class Impl>
class MissionProviderComponent final : public StageAdapterBase<Impl> {
 public:
  // Statuses come as a queue, not the table's latest: a refusal followed at once by the
  // running mission's progress must both reach the outside.
  static constexpr std::size_t kStatusDepth = 32;

  void configure(runtime::Context& ctx) override {
    status_ = ctx.reader<msgs::MissionStatus>(topics::kMissionStatus, runtime::ReaderOptions::queue(kStatusDepth));
    requests_ = ctx.writer<msgs::MissionRequest>(topics::kMissionRequest);
    this->configure_impl(ctx, runtime::Trigger::periodic(10));
  }
  void step() override {
    in_.now = this->ctx_->now();
    in_.statuses.clear();
    while (auto s = status_->take()) in_.statuses.push_back(std::move(s));
    out_.requests.clear();
    this->impl_.exchange(in_, out_);
    for (auto& r : out_.requests) {
      r.stamp = in_.now;
      requests_.publish(std::move(r));
    }
  }

 private:
  runtime::Reader<msgs::MissionStatus>* status_ = nullptr;
  runtime::Writer<msgs::MissionRequest> requests_;
  ProviderInputs in_;
  ProviderOutputs out_;
};

}  // namespace onestack::stages
