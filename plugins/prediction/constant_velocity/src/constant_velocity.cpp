// Constant-velocity / constant-turn prediction: the fallback the paper names for traffic
// participants that follow no route (Sec. II-C4), used for every object until the
// route-based IDM/EKF prediction exists.
#include <cmath>

#include "onestack/stages/prediction_stage.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;

class ConstantVelocity final : public stages::PredictionStage {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_double("horizon", 5.0, "s", "prediction horizon", 0.5, 30).add_double("step", 0.25, "s", "time between predicted points", 0.05, 5);
    s.add_int("reserve_objects", 128, "", "objects kept ready with room for their predictions (over all held lists): no allocation up to that", 0, 100000);
    return s;
  }
  void configure(rt::Context& ctx) override {
    horizon_ = ctx.params().get_double("horizon");
    step_ = ctx.params().get_double("step");
    points_ = static_cast<std::size_t>(horizon_ / step_ + 1e-9) + 2;
    reserve(static_cast<std::size_t>(ctx.params().get_int("reserve_objects")), points_);
  }
  void predict(const stages::PredictionInputs& in, msgs::ObjectList& out) override {
    for (const auto& o : in.objects->objects) {
      msgs::Object& p = append(out);  // storage kept from earlier lists
      msgs::assign_state(p, o);
      p.predictions.resize(1);
      msgs::PredictedTrajectory& t = p.predictions.front();
      t.probability = 1.0;
      t.points.clear();
      t.points.reserve(points_);  // once per new object: all its points in one block
      double x = o.position.x, y = o.position.y, h = o.heading;
      for (double tt = 0; tt <= horizon_ + 1e-9; tt += step_) {
        t.points.push_back({tt, x, y, h, o.velocity});
        x += o.velocity * std::cos(h) * step_;
        y += o.velocity * std::sin(h) * step_;
        h += o.yaw_rate * step_;
      }
    }
  }

 private:
  double horizon_ = 5, step_ = 0.25;
  std::size_t points_ = 21;
};

}  // namespace onestack::plugins

ONESTACK_PLUGIN("constant_velocity_prediction",
                ONESTACK_STAGE(onestack::plugins::ConstantVelocity, "constant_velocity_prediction",
                               "constant velocity and turn rate prediction"))
