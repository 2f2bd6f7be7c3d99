scenario: urban_dense_traffic
description: "dense arterial traffic, both lanes, vehicles changing lanes around the ego"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 70
seed: 39
ego: {start: {x: -280, y: -5.25, yaw_deg: 0}, goals: [{x: 40, y: -1.75}]}
actors:
  - {id: d0, type: vehicle, start: {x: -300, y: -1.75, yaw_deg: 0}, goals: [{x: 250, y: -1.75}], speed: 12, initial_speed: 10}
  - {id: d2, type: vehicle, start: {x: -256, y: -1.75, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 14, initial_speed: 10}
  - {id: d3, type: vehicle, start: {x: -234, y: -5.25, yaw_deg: 0}, goals: [{x: 250, y: -1.75}], speed: 15, initial_speed: 10}
  - {id: d4, type: vehicle, start: {x: -212, y: -1.75, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 12, initial_speed: 10}
  - {id: d5, type: vehicle, start: {x: -190, y: -5.25, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 13, initial_speed: 10}
  - {id: d6, type: vehicle, start: {x: -168, y: -1.75, yaw_deg: 0}, goals: [{x: 250, y: -1.75}], speed: 14, initial_speed: 10}
  - {id: d7, type: vehicle, start: {x: -146, y: -5.25, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 15, initial_speed: 10}
expect: {min_score: 0.6, must_complete: true}
