scenario: urban_blind_junction
description: "junction J1 behind corner buildings: a car from the right is hidden until the ego is at the junction"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 40
seed: 27
ego: {start: {x: -98.5, y: 55, yaw_deg: 90}, goals: [{x: -98.5, y: 200}]}
actors:
  - {id: hidden, type: vehicle, start: {x: -55, y: 101.5, yaw_deg: 180}, goals: [{x: -200, y: 101.5}], speed: 8, initial_speed: 8}
expect: {min_score: 0.6, must_complete: true}
