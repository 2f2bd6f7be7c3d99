scenario: urban_narrow_oncoming
description: "narrow street with parked cars and two oncoming cars at 30 km/h; keep in lane past them"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 45
seed: 22
ego: {start: {x: -205, y: 98.5, yaw_deg: 0}, goals: [{x: -116, y: 98.5}]}
actors:
  - {id: p0, type: parked_car, start: {x: -195, y: 95.75, yaw_deg: 0}, length: 4.5, width: 1.8}
  - {id: p1, type: parked_car, start: {x: -181, y: 95.75, yaw_deg: 0}, length: 4.5, width: 1.8}
  - {id: p2, type: parked_car, start: {x: -167, y: 95.75, yaw_deg: 0}, length: 4.5, width: 1.8}
  - {id: p3, type: parked_car, start: {x: -153, y: 95.75, yaw_deg: 0}, length: 4.5, width: 1.8}
  - {id: p4, type: parked_car, start: {x: -139, y: 95.75, yaw_deg: 0}, length: 4.5, width: 1.8}
  - {id: on1, type: vehicle, start: {x: -116, y: 101.5, yaw_deg: 180}, goals: [{x: -215, y: 101.5}], speed: 8, initial_speed: 8}
  - {id: on2, type: vehicle, start: {x: -95, y: 101.5, yaw_deg: 180}, goals: [{x: -215, y: 101.5}], speed: 8, initial_speed: 6, trigger_s: 3}
expect: {min_score: 0.6, must_complete: true}
