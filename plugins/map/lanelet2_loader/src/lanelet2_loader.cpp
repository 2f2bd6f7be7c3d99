// Loads a Lanelet2 OSM map and publishes it once on the latched `map` topic.
#include <cmath>

#include "onestack/map/osm_loader.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/topics.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;

class Lanelet2Loader final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("file", "", "Lanelet2 OSM map, relative to the pipeline file")
        .add_string("projection", "auto", "auto: local_x/local_y when every node has them, else utm",
                    {"auto", "utm", "local_xy"})
        .add_double("origin_lat", NAN, "deg", "UTM origin latitude (default: the first node)", -90, 90)
        .add_double("origin_lon", NAN, "deg", "UTM origin longitude", -180, 180)
        .add_bool("fail_on_errors", false, "refuse a map with element errors (not just warn)");
    return s;
  }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    const std::string file = p.get_string("file");
    if (file.empty()) throw std::runtime_error("parameter 'file' is required");
    map::LoadOptions opts;
    const std::string proj = p.get_string("projection");
    opts.projection = proj == "utm" ? map::LoadOptions::Projection::kUtm
                      : proj == "local_xy" ? map::LoadOptions::Projection::kLocalXY
                                           : map::LoadOptions::Projection::kAuto;
    const double lat = p.get_double("origin_lat"), lon = p.get_double("origin_lon");
    if (std::isnan(lat) != std::isnan(lon)) throw std::runtime_error("give both origin_lat and origin_lon, or neither");
    if (!std::isnan(lat)) opts.origin = msgs::GeoPoint{lat, lon, 0};
    map_ = map::load_osm_file(ctx.resolve_path(file), opts);
    for (const auto& issue : map_->issues) {
      if (issue.severity == map::MapIssue::Severity::kError) ctx.log().error("{}", issue.str(map_->source));
      else ctx.log().warn("{}", issue.str(map_->source));
    }
    if (p.get_bool("fail_on_errors") && map_->errors() > 0)
      throw std::runtime_error(map_->source + ": " + std::to_string(map_->errors()) + " element errors (fail_on_errors)");
    out_ = ctx.writer<map::LaneletMap>(topics::kMap, {.latched = true});
    ctx.set_default_trigger(rt::Trigger::periodic(1));
  }

  void start() override { published_ = false; }

  void step() override {
    if (!published_) {
      map_->stamp = ctx_->now();
      out_.publish(std::shared_ptr<const map::LaneletMap>(map_));
      published_ = true;
    }
    if (map_->errors() > 0)
      ctx_->status().warn("map has element errors",
                          {{"errors", std::to_string(map_->errors())}, {"warnings", std::to_string(map_->warnings())}});
    else
      ctx_->status().ok("map published");
  }

 private:
  rt::Context* ctx_ = nullptr;
  std::shared_ptr<map::LaneletMap> map_;
  rt::Writer<map::LaneletMap> out_;
  bool published_ = false;
};

}  // namespace onestack::plugins

ONESTACK_PLUGIN("lanelet2_loader", ONESTACK_COMPONENT(onestack::plugins::Lanelet2Loader, "lanelet2_map_loader", "generic",
                                                      "loads a Lanelet2 OSM map and publishes it on `map` (latched)"))
