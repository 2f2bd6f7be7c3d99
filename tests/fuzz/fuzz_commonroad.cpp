// Fuzz target for the CommonRoad import (tools/fuzz-commonroad; replayed by ctest). Any
// outcome but an import or a ConfigError is a bug; and what an import writes must load: the
// map without errors, the scenario file without a ConfigError.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>

#include "onestack/map/osm_loader.hpp"
#include "onestack/runtime/error.hpp"
#include "onestack/scenario/commonroad.hpp"
#include "onestack/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  onestack::scenario::CommonRoadImport im;
  try {
    im = onestack::scenario::import_commonroad_text(text, "fuzz.xml", "map.osm");
  } catch (const onestack::runtime::ConfigError&) {
    return 0;
  }
  try {
    onestack::map::load_osm_string(im.osm, "map.osm");
  } catch (const onestack::map::MapError& e) {
    std::cerr << "an import wrote a map that does not load: " << e.what() << "\n";
    std::abort();
  }
  try {
    onestack::scenario::Scenario::parse(im.scenario_yaml, "scenario.yaml");
  } catch (const onestack::runtime::ConfigError& e) {
    std::cerr << "an import wrote a scenario that does not parse: " << e.what() << "\n" << im.scenario_yaml;
    std::abort();
  }
  return 0;
}

#ifdef ONESTACK_FUZZ_REPLAY
#include "replay_main.hpp"
#endif
