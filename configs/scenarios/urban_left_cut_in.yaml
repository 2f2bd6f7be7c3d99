scenario: urban_left_cut_in
description: "a car in the inner lane cuts in 12 m ahead of the ego (left-hand traffic)"
map: ../maps/urban_left.osm
rules: gb
vehicles: [cocar, ez10_shuttle]
duration_s: 50
seed: 136
ego: {start: {x: 280, y: -5.25, yaw_deg: -180}, speed: 12, goals: [{x: -40, y: -5.25}]}
actors:
  - {id: cutter, type: vehicle, start: {x: 262, y: -1.75, yaw_deg: -180}, goals: [{x: -250, y: -5.25}], speed: 15, initial_speed: 14, lane_change: {at_s: 4, to: left}, mobil: false}
expect: {min_score: 0.6, must_complete: true}
