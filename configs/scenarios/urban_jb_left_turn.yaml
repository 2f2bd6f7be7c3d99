scenario: urban_jb_left_turn
description: "turn left at the lit junction JB into street B across oncoming traffic"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 70
seed: 41
ego: {start: {x: -40, y: -1.75, yaw_deg: 0}, goals: [{x: 81.5, y: 60}]}
actors:
  - {id: on0, type: vehicle, start: {x: 180, y: 1.75, yaw_deg: 180}, goals: [{x: -250, y: 1.75}], speed: 12, initial_speed: 11}
  - {id: on1, type: vehicle, start: {x: 215, y: 1.75, yaw_deg: 180}, goals: [{x: -250, y: 1.75}], speed: 12, initial_speed: 11}
  - {id: on2, type: vehicle, start: {x: 250, y: 1.75, yaw_deg: 180}, goals: [{x: -250, y: 1.75}], speed: 12, initial_speed: 11}
expect: {min_score: 0.6, must_complete: true}
