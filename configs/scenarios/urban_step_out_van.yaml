scenario: urban_step_out_van
description: "a pedestrian steps out from behind a parked van (2.6 m high) on the kerb side"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 40
seed: 24
ego: {start: {x: -98.5, y: 18, yaw_deg: 90}, goals: [{x: -98.5, y: 88}]}
actors:
  - {id: van, type: parked_car, start: {x: -95.75, y: 50, yaw_deg: 90}, length: 5.5, width: 2, height: 2.6}
  - {id: walker, type: pedestrian, path: [{x: -95, y: 54}, {x: -103, y: 54}], speed: 1.2, trigger_ego_within_m: 18}
expect: {min_score: 0.6, must_complete: true}
