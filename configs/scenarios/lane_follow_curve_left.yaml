scenario: lane_follow_curve_left
description: left-hand traffic (GB rules, mirrored town) through the curve onto the west leg
map: ../maps/town_left.osm
rules: gb
vehicles: [cocar, ez10_shuttle]
duration_s: 60
seed: 7
ego:
  start: {x: -1.75, y: 30, yaw_deg: 90}
  goals: [{x: -150, y: 118.25}]
expect: {min_score: 0.6, must_complete: true}
