scenario: urban_roundabout_three_quarters
description: "from street B through three quarters of the roundabout to the west arm"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 80
seed: 32
ego: {start: {x: 81.5, y: 20, yaw_deg: 90}, goals: [{x: -5, y: 101.5}]}
expect: {min_score: 0.6, must_complete: true}
