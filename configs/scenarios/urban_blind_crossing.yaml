scenario: urban_blind_crossing
description: "junction J1 behind buildings: a cyclist comes from the right along D"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 40
seed: 28
ego: {start: {x: -98.5, y: 55, yaw_deg: 90}, goals: [{x: -98.5, y: 200}]}
actors:
  - {id: bike, type: cyclist, start: {x: -70, y: 101.5, yaw_deg: 180}, goals: [{x: -200, y: 101.5}], initial_speed: 5}
expect: {min_score: 0.6, must_complete: true}
