scenario: lane_follow_curve
description: follow the north arm through the 90 degree curve (R 40 m) onto the east leg
map: ../maps/town_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 60
seed: 1
ego:
  start: {x: 1.75, y: 30, yaw_deg: 90}
  goals: [{x: 150, y: 118.25}]
expect: {min_score: 0.6, must_complete: true}
