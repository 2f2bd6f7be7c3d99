scenario: urban_rbl_priority
description: "unmarked junction J2: a car comes from the left and has to let the ego (eastbound on D) pass"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 40
seed: 26
ego: {start: {x: -80, y: 98.5, yaw_deg: 0}, goals: [{x: 40, y: 98.5}]}
actors:
  - {id: from_left, type: vehicle, start: {x: -21.5, y: 170, yaw_deg: -90}, goals: [{x: -21.5, y: 45}], speed: 8, initial_speed: 8}
expect: {min_score: 0.6, must_complete: true}
