scenario: urban_cut_in
description: "a car in the inner lane cuts in 12 m ahead of the ego"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 50
seed: 36
ego: {start: {x: -280, y: -5.25, yaw_deg: 0}, speed: 12, goals: [{x: 40, y: -5.25}]}
actors:
  - {id: cutter, type: vehicle, start: {x: -262, y: -1.75, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 15, initial_speed: 14, lane_change: {at_s: 4, to: right}, mobil: false}
expect: {min_score: 0.6, must_complete: true}
