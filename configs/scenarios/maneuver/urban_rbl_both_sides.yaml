scenario: urban_rbl_both_sides
description: "unmarked junction J2, right before left: the ego (eastbound on D) yields to a car from the right (northbound on C) while a car from the left (southbound on C) waits for the ego"
map: ../../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 40
seed: 43
ego: {start: {x: -80, y: 98.5, yaw_deg: 0}, goals: [{x: 40, y: 98.5}]}
actors:
  - {id: from_right, type: vehicle, start: {x: -18.5, y: 45, yaw_deg: 90}, goals: [{x: -18.5, y: 195}], speed: 8, initial_speed: 8, trigger_s: 2.5}
  - {id: from_left, type: vehicle, start: {x: -21.5, y: 175, yaw_deg: -90}, goals: [{x: -21.5, y: 45}], speed: 8, initial_speed: 8, trigger_s: 1}
expect: {min_score: 0.6, must_complete: true}
