// GNSS + odometry extended Kalman filter (paper Sec. II-B, the GNSS-RTK localization).
// State [x, y, yaw, v] of the vehicle reference point; prediction with wheel speed and
// yaw rate (constant turn rate and velocity), updates with the GNSS position (antenna
// lever arm removed) and, when given, the GNSS/INS heading.
#include <cmath>
#include <optional>

#include <Eigen/Dense>

#include "onestack/map/lanelet_map.hpp"
#include "onestack/map/projector.hpp"
#include "onestack/stages/localization_stage.hpp"
#include "onestack/vehicles/vehicle.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;
using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

class EkfGnssOdom final : public stages::LocalizationStage {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("vehicle", "", "vehicle file: the GNSS antenna's lever arm (empty: antenna at the reference point)")
        .add_double("process_pos_std", 0.05, "m/sqrt(s)", "position process noise", 0, 10)
        .add_double("process_yaw_std", 0.02, "rad/sqrt(s)", "heading process noise", 0, 10)
        .add_double("process_speed_std", 0.5, "m/s/sqrt(s)", "speed process noise", 0, 100)
        .add_double("odometry_speed_std", 0.05, "m/s", "wheel speed noise", 0.001, 10)
        .add_double("max_gnss_gap", 1.0, "s", "WARN when no fix for longer than this", 0.1, 60);
    return s;
  }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    q_ = Vec4(p.get_double("process_pos_std"), p.get_double("process_pos_std"), p.get_double("process_yaw_std"),
              p.get_double("process_speed_std"))
             .array()
             .square();
    odo_var_ = std::pow(p.get_double("odometry_speed_std"), 2);
    max_gap_ = p.get_double("max_gnss_gap");
    if (const std::string v = p.get_string("vehicle"); !v.empty()) {
      const auto d = vehicles::VehicleDescription::load(ctx.resolve_path(v));
      for (const auto& m : d.sensors)
        if (m.type == "gnss_ins") {
          lever_x_ = m.x, lever_y_ = m.y;
          break;
        }
    }
    map_ = ctx.reader<map::LaneletMap>(topics::kMap);
  }

  void start() override {
    initialized_ = false;
    last_ = rt::Time{0};
    last_fix_ = rt::Time{0};
  }

  std::optional<msgs::Pose> localize(const stages::LocalizationInputs& in) override {
    if (!projector_) {
      auto m = map_->latest();
      if (!m) return std::nullopt;
      projector_.emplace(m->origin);
    }
    const double dt = initialized_ ? rt::to_seconds(in.now - last_) : 0;
    last_ = in.now;
    if (initialized_ && dt > 0) predict(dt, in.vehicle.get());
    for (const auto& fix : in.gnss) update(*fix);
    if (initialized_ && in.vehicle) {  // wheel speed as a direct measurement of v
      const double y = in.vehicle->speed - x_(3);
      const double s = P_(3, 3) + odo_var_;
      const Vec4 k = P_.col(3) / s;
      x_ += k * y;
      P_ -= k * P_.row(3);
    }
    if (!initialized_) return std::nullopt;
    if (rt::to_seconds(in.now - last_fix_) > max_gap_)
      ctx_->status().warn("no GNSS fix for " + std::to_string(rt::to_seconds(in.now - last_fix_)) + " s: dead reckoning");
    msgs::Pose out;
    out.pose.position = {x_(0), x_(1), 0};
    out.pose.orientation = msgs::Quaternion::from_yaw(x_(2));
    out.linear_velocity = {x_(3), 0, 0};
    out.angular_velocity = {0, 0, yaw_rate_};
    out.covariance[0] = P_(0, 0);
    out.covariance[1] = P_(0, 1);
    out.covariance[6] = P_(1, 0);
    out.covariance[7] = P_(1, 1);
    out.covariance[35] = P_(2, 2);
    out.reference = projector_->origin();
    out.valid = true;
    return out;
  }

 private:
  void predict(double dt, const msgs::VehicleState* odo) {
    if (odo) yaw_rate_ = odo->yaw_rate;
    const double yaw = x_(2), v = x_(3);
    x_(0) += v * std::cos(yaw) * dt;
    x_(1) += v * std::sin(yaw) * dt;
    x_(2) = std::remainder(yaw + yaw_rate_ * dt, 2 * M_PI);
    Mat4 F = Mat4::Identity();
    F(0, 2) = -v * std::sin(yaw) * dt;
    F(0, 3) = std::cos(yaw) * dt;
    F(1, 2) = v * std::cos(yaw) * dt;
    F(1, 3) = std::sin(yaw) * dt;
    P_ = F * P_ * F.transpose();
    P_.diagonal() += q_ * dt;
  }

  void update(const msgs::GnssFix& fix) {
    if (fix.status == msgs::GnssFix::Status::kNoFix) return;
    const auto a = projector_->forward(fix.position.latitude, fix.position.longitude);
    const bool has_heading = std::isfinite(fix.heading) && fix.heading_std > 0;
    if (!initialized_) {
      const double yaw = has_heading ? fix.heading : 0;
      x_ << a.x - lever_x_ * std::cos(yaw) + lever_y_ * std::sin(yaw), a.y - lever_x_ * std::sin(yaw) - lever_y_ * std::cos(yaw), yaw, 0;
      P_ = Vec4(1, 1, has_heading ? 0.01 : 10, 4).asDiagonal();
      initialized_ = true;
      last_fix_ = fix.stamp;
      return;
    }
    last_fix_ = fix.stamp;
    // Position of the antenna: h(x) = p + R(yaw) * lever
    const double c = std::cos(x_(2)), s = std::sin(x_(2));
    Eigen::Vector2d h(x_(0) + lever_x_ * c - lever_y_ * s, x_(1) + lever_x_ * s + lever_y_ * c);
    Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
    H(0, 0) = 1, H(1, 1) = 1;
    H(0, 2) = -lever_x_ * s - lever_y_ * c;
    H(1, 2) = lever_x_ * c - lever_y_ * s;
    Eigen::Matrix2d R;
    R << std::max(1e-4, fix.position_covariance[0]), fix.position_covariance[1], fix.position_covariance[3],
        std::max(1e-4, fix.position_covariance[4]);
    const Eigen::Vector2d y = Eigen::Vector2d(a.x, a.y) - h;
    const Eigen::Matrix2d S = H * P_ * H.transpose() + R;
    // Reject outliers (Mahalanobis distance, chi-square 2 dof at 99.9 %).
    if (y.transpose() * S.inverse() * y > 13.8) {
      ++rejected_;
      ctx_->status().warn("GNSS fix rejected as an outlier", {{"rejected", std::to_string(rejected_)}});
      return;
    }
    const Eigen::Matrix<double, 4, 2> K = P_ * H.transpose() * S.inverse();
    x_ += K * y;
    P_ = (Mat4::Identity() - K * H) * P_;
    if (has_heading) {
      const double yh = std::remainder(fix.heading - x_(2), 2 * M_PI);
      const double sh = P_(2, 2) + fix.heading_std * fix.heading_std;
      const Vec4 k = P_.col(2) / sh;
      x_ += k * yh;
      P_ -= k * P_.row(2);
    }
    x_(2) = std::remainder(x_(2), 2 * M_PI);
  }

  rt::Context* ctx_ = nullptr;
  rt::Reader<map::LaneletMap>* map_ = nullptr;
  std::optional<map::Projector> projector_;
  Vec4 x_ = Vec4::Zero(), q_ = Vec4::Zero();
  Mat4 P_ = Mat4::Identity();
  double odo_var_ = 0.0025, yaw_rate_ = 0, max_gap_ = 1, lever_x_ = 0, lever_y_ = 0;
  bool initialized_ = false;
  rt::Time last_{0}, last_fix_{0};
  std::uint64_t rejected_ = 0;
};

}  // namespace onestack::plugins

ONESTACK_PLUGIN("ekf_gnss_odom", ONESTACK_STAGE(onestack::plugins::EkfGnssOdom, "ekf_gnss_odom",
                                                 "GNSS + odometry extended Kalman filter"))
