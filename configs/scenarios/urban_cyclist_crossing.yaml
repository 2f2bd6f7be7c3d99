scenario: urban_cyclist_crossing
description: "a cyclist crosses junction J2 from the right on D"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 45
seed: 44
ego: {start: {x: -18.5, y: 50, yaw_deg: 90}, goals: [{x: -18.5, y: 180}]}
actors:
  - {id: bike, type: cyclist, start: {x: 15, y: 101.5, yaw_deg: 180}, goals: [{x: -200, y: 101.5}], initial_speed: 5}
expect: {min_score: 0.6, must_complete: true}
