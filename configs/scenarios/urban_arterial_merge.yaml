scenario: urban_arterial_merge
description: "vehicles from the on-ramp merge into the ego's lane at x = -200"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 60
seed: 34
ego: {start: {x: -290, y: -5.25, yaw_deg: 0}, goals: [{x: 40, y: -5.25}]}
actors:
  - {id: m1, type: vehicle, start: {x: -330, y: -26.25, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 14, initial_speed: 12}
  - {id: m2, type: vehicle, start: {x: -360, y: -26.25, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 14, initial_speed: 12}
expect: {min_score: 0.6, must_complete: true}
