scenario: urban_left_jaywalker
description: "a pedestrian crosses the arterial mid-block, no crosswalk, as the ego approaches (left-hand traffic)"
map: ../maps/urban_left.osm
rules: gb
vehicles: [cocar, ez10_shuttle]
duration_s: 50
seed: 145
ego: {start: {x: 80, y: -5.25, yaw_deg: -180}, goals: [{x: -60, y: -5.25}]}
actors:
  - {id: jay, type: pedestrian, path: [{x: 10, y: -9}, {x: 10, y: 9}], speed: 1.5, trigger_ego_within_m: 45}
expect: {min_score: 0.6, must_complete: true}
