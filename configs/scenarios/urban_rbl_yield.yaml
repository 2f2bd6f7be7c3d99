scenario: urban_rbl_yield
description: "unmarked junction J2: a car comes from the right, the ego (northbound on C) must let it pass"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 40
seed: 25
ego: {start: {x: -18.5, y: 50, yaw_deg: 90}, goals: [{x: -18.5, y: 180}]}
actors:
  - {id: from_right, type: vehicle, start: {x: 25, y: 101.5, yaw_deg: 180}, goals: [{x: -200, y: 101.5}], speed: 8, initial_speed: 8}
expect: {min_score: 0.6, must_complete: true}
