// Once warm, a frame of the LiDAR pipeline does not touch the heap: the global operator
// new is replaced to count every allocation.

#include <catch2/catch.hpp>

#include "../../../../tests/support/counting_new.hpp"

#include "onestack/lidar/pipeline.hpp"
#include "synthetic.hpp"

using onestack::test::g_allocations;

using namespace onestack::lidar;

TEST_CASE("a warm frame of the whole LiDAR pipeline allocates nothing") {
  // Two sensors, three cars driving through the scene; the same scene frame after frame
  // with the cars moved, so tracks are born, confirmed and kept.
  test::SimSensor s;
  std::vector<SensorSetup> sensors(2);
  for (int k = 0; k < 2; ++k) {
    sensors[k].layout = s.layout();
    sensors[k].x = k == 0 ? 1.5 : -1.5;
    sensors[k].z = s.height;
    sensors[k].ground.sensor_height = s.height;
  }
  PipelineParams pp;
  pp.ego_length = 4.5, pp.ego_width = 1.8;
  LidarPipeline pipe(pp, sensors);
  const auto scans_at = [&](int frame, std::vector<Point>& a, std::vector<Point>& b) {
    const double t = frame * 0.1;
    const std::vector<test::SimBox> boxes{{10 + 5 * t, 4, 0, 4.5, 1.8, 1.5}, {30 - 8 * t, -4, 0, 4.5, 1.8, 1.5}, {-12, 6, 0.5, 4, 1.8, 1.4}};
    a = test::cast(s, boxes, static_cast<unsigned>(frame));
    b = a;  // the second sensor sees the same returns (enough for the allocation count)
  };
  std::vector<std::vector<Point>> frames_a(40), frames_b(40);
  for (int f = 0; f < 40; ++f) scans_at(f, frames_a[f], frames_b[f]);
  const auto run = [&](int f) {
    const std::span<const Point> scans[2] = {frames_a[f], frames_b[f]};
    pipe.process(0, 0, 0, 0.1, scans);
  };
  for (int f = 0; f < 20; ++f) run(f);  // warm-up: buffers and the track list grow
  REQUIRE(!pipe.dynamic_tracks().empty());
  const auto before = g_allocations.load();
  for (int f = 20; f < 40; ++f) run(f);
  CHECK(g_allocations.load() - before == 0);
  CHECK(!pipe.dynamic_tracks().empty());
}
