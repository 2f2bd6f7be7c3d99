scenario: urban_ego_merge
description: "the ego takes the on-ramp and merges into arterial traffic"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 70
seed: 35
ego: {start: {x: -370, y: -26.25, yaw_deg: 0}, goals: [{x: 40, y: -5.25}]}
actors:
  - {id: a1, type: vehicle, start: {x: -300, y: -5.25, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 16, initial_speed: 15}
  - {id: a2, type: vehicle, start: {x: -270, y: -5.25, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 16, initial_speed: 15}
expect: {min_score: 0.6, must_complete: true}
