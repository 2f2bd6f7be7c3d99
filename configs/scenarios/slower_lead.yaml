scenario: slower_lead
description: a slower vehicle (4 m/s) drives ahead in the same lane; follow it at a safe gap
map: ../maps/town_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 70
seed: 5
ego:
  start: {x: -240, y: -1.75, yaw_deg: 0}
  goals: [{x: -30, y: -1.75}]
actors:
  - id: lead
    type: vehicle
    start: {x: -205, y: -1.75, yaw_deg: 0}
    goals: [{x: 200, y: -1.75}]
    speed: 4.0
expect: {min_score: 0.6, must_complete: true}
