#pragma once
// Localization stage (paper Sec. II-B): fuses GNSS, IMU and odometry (or scan
// matching) into the world -> vehicle pose that every component reads.
#include <optional>
#include <vector>

#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/sensors.hpp"
#include "onestack/stages/stage_component.hpp"

namespace onestack::stages {

struct LocalizationInputs {
  runtime::Time now{0};
  std::vector<std::shared_ptr<const msgs::GnssFix>> gnss;  // since the last step, oldest first
  std::vector<std::shared_ptr<const msgs::Imu>> imu;
  std::shared_ptr<const msgs::VehicleState> vehicle;       // latest
};

template <class Impl>
class LocalizationComponent;

class LocalizationStage : public Stage {
 public:
  static constexpr const char* kStageName = "localization";
  template <class Impl>
  using ComponentFor = LocalizationComponent<Impl>;
  // The pose at `in.now`, or nothing while not initialised.
  virtual std::optional<msgs::Pose> localize(const LocalizationInputs& in) = 0;
};

template <class Impl>
class LocalizationComponent final : public StageAdapterBase<Impl> {
 public:
  void configure(runtime::Context& ctx) override {
    gnss_ = this->template input<msgs::GnssFix>(ctx, topics::kGnss);
    imu_ = this->template input<msgs::Imu>(ctx, topics::kImu, true);
    vehicle_ = this->template input<msgs::VehicleState>(ctx, topics::kVehicleState, true);
    out_ = ctx.writer<msgs::Pose>(topics::kPose);
    this->configure_impl(ctx, runtime::Trigger::periodic(50));
  }
  void step() override {
    in_.now = this->ctx_->now();
    in_.gnss.clear();
    in_.imu.clear();
    while (auto m = gnss_->take()) in_.gnss.push_back(std::move(m));
    while (auto m = imu_->take()) in_.imu.push_back(std::move(m));
    in_.vehicle = vehicle_->latest();
    auto pose = this->impl_.localize(in_);
    if (!pose) {
      this->ctx_->status().warn("not localized");
      return;
    }
    pose->stamp = in_.now;
    out_.publish(std::move(*pose));
    this->ctx_->status().ok();
  }

 private:
  runtime::Reader<msgs::GnssFix>* gnss_ = nullptr;
  runtime::Reader<msgs::Imu>* imu_ = nullptr;
  runtime::Reader<msgs::VehicleState>* vehicle_ = nullptr;
  runtime::Writer<msgs::Pose> out_;
  LocalizationInputs in_;
};

}  // namespace onestack::stages
