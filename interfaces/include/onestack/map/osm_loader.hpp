#pragma once
// Reads Lanelet2 OSM XML into a LaneletMap. Coordinates: a UTM projection around the
// origin (as Lanelet2's UtmProjector: the origin's zone, offsets subtracted), or the
// nodes' local_x / local_y tags (as Autoware maps carry). Element-level problems
// (missing node, dangling reference, open area, unknown tag value) become MapIssues with
// the element id and file line, and the element is skipped; only a file that cannot be
// read or parsed as XML throws.
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "onestack/map/lanelet_map.hpp"

namespace onestack::map {

class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LoadOptions {
  enum class Projection { kAuto, kUtm, kLocalXY };
  Projection projection = Projection::kAuto;  // auto: local_xy when every node has local_x/local_y
  std::optional<msgs::GeoPoint> origin;       // default: the first node
};

std::shared_ptr<LaneletMap> load_osm_file(const std::filesystem::path& file, const LoadOptions& options = {});
std::shared_ptr<LaneletMap> load_osm_string(const std::string& text, const std::string& name,
                                            const LoadOptions& options = {});

}  // namespace onestack::map
