// A partner's planner: implements one method of the planner stage interface; the stage
// adapter reads the fixed topics, calls plan() on its trigger and publishes Curvepoints.
#include <cmath>

#include "onestack/stages/planner_stage.hpp"

namespace partner {

class MyPlanner final : public onestack::stages::PlannerStage {
 public:
  static onestack::runtime::ParamSchema schema() {
    onestack::runtime::ParamSchema s;
    s.add_double("speed", 4.0, "m/s", "speed along the path", 0.0, 30.0)
        .add_double("radius", 20.0, "m", "radius of the circular path", 1.0, 1000.0)
        .add_int("points", 50, "", "points per trajectory", 2, 512);
    return s;
  }
  void configure(onestack::runtime::Context& ctx) override {
    speed_ = ctx.params().get_double("speed");
    radius_ = ctx.params().get_double("radius");
    points_ = static_cast<int>(ctx.params().get_int("points"));
  }
  bool plan(const onestack::stages::PlannerInputs& in, onestack::msgs::Curvepoints& out) override {
    // A left-turning arc starting at the vehicle, sampled every 0.5 m.
    out.spacing = 0.5;
    const double x0 = in.pose->pose.position.x, y0 = in.pose->pose.position.y;
    const double yaw0 = in.pose->pose.orientation.yaw();
    const double dphi = 2.0 * std::asin(out.spacing / (2.0 * radius_));  // equal chords
    for (int i = 0; i < points_; ++i) {
      const double phi = dphi * i;
      const double x = x0 + radius_ * (std::sin(yaw0 + phi) - std::sin(yaw0));
      const double y = y0 - radius_ * (std::cos(yaw0 + phi) - std::cos(yaw0));
      out.push_back({x, y, yaw0 + phi, 1.0 / radius_, speed_, 0.0});
    }
    return true;
  }

 private:
  double speed_ = 4.0, radius_ = 20.0;
  int points_ = 50;
};

}  // namespace partner

ONESTACK_PLUGIN("my_plugin", ONESTACK_STAGE(partner::MyPlanner, "my_planner", "circular-arc planner (template)"))
