scenario: urban_side_street_exit
description: "leave street A at junction JA onto the priority arterial (right_of_way), with arterial traffic"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 70
seed: 42
ego: {start: {x: -101.5, y: 60, yaw_deg: -90}, goals: [{x: 40, y: -1.75}]}
actors:
  - {id: w1, type: vehicle, start: {x: -230, y: -1.75, yaw_deg: 0}, goals: [{x: 250, y: -1.75}], speed: 16, initial_speed: 16, mobil: false}
  - {id: w2, type: vehicle, start: {x: 20, y: 1.75, yaw_deg: 180}, goals: [{x: -290, y: 1.75}], speed: 13, initial_speed: 13, mobil: false}
expect: {min_score: 0.6, must_complete: true}
