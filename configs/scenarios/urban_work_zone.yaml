scenario: urban_work_zone
description: "cones close the outer eastbound lane for 40 m: change to the inner lane and back"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 50
seed: 38
ego: {start: {x: -60, y: -5.25, yaw_deg: 0}, goals: [{x: 200, y: -5.25}]}
actors:
  - {id: c0, type: static_object, start: {x: -20, y: -6.05, yaw_deg: 0}}
  - {id: c1, type: static_object, start: {x: -16, y: -4.45, yaw_deg: 0}}
  - {id: c2, type: static_object, start: {x: -12, y: -6.05, yaw_deg: 0}}
  - {id: c3, type: static_object, start: {x: -8, y: -4.45, yaw_deg: 0}}
  - {id: c4, type: static_object, start: {x: -4, y: -6.05, yaw_deg: 0}}
  - {id: c5, type: static_object, start: {x: 0, y: -4.45, yaw_deg: 0}}
  - {id: c6, type: static_object, start: {x: 4, y: -6.05, yaw_deg: 0}}
  - {id: c7, type: static_object, start: {x: 8, y: -4.45, yaw_deg: 0}}
  - {id: c8, type: static_object, start: {x: 12, y: -6.05, yaw_deg: 0}}
  - {id: c9, type: static_object, start: {x: 16, y: -4.45, yaw_deg: 0}}
  - {id: c10, type: static_object, start: {x: 20, y: -6.05, yaw_deg: 0}}
expect: {min_score: 0.6, must_complete: true}
