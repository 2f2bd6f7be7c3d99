scenario: urban_roundabout_traffic
description: "roundabout with traffic from the north arm circulating past the west entry: yield to it"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 70
seed: 31
ego: {start: {x: 0, y: 98.5, yaw_deg: 0}, goals: [{x: 160, y: 98.5}]}
actors:
  - {id: ring0, type: vehicle, start: {x: 78.5, y: 175, yaw_deg: -90}, goals: [{x: 78.5, y: 40}], speed: 7, initial_speed: 6}
  - {id: ring1, type: vehicle, start: {x: 78.5, y: 190, yaw_deg: -90}, goals: [{x: 78.5, y: 40}], speed: 7, initial_speed: 6}
expect: {min_score: 0.6, must_complete: true}
