scenario: unprotected_turn
description: westbound left turn into the south arm across oncoming traffic on a green light
map: ../maps/town_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 80
seed: 6
ego:
  start: {x: 150, y: 1.75, yaw_deg: 180}
  goals: [{x: -1.75, y: -120}]
actors:
  - id: oncoming_1
    type: vehicle
    start: {x: -160, y: -1.75, yaw_deg: 0}
    goals: [{x: 200, y: -1.75}]
    speed: 10.0
  - id: oncoming_2
    type: vehicle
    start: {x: -220, y: -5.25, yaw_deg: 0}
    goals: [{x: 200, y: -5.25}]
    speed: 9.0
expect: {min_score: 0.6, must_complete: true}
