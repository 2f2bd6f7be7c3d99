scenario: parked_car_block
description: a parked car blocks the outer eastbound lane; pass it through the inner lane (dashed marking)
map: ../maps/town_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 70
seed: 4
ego:
  start: {x: -240, y: -5.25, yaw_deg: 0}
  goals: [{x: -40, y: -5.25}]
actors:
  - {id: parked, type: parked_car, start: {x: -150, y: -5.25, yaw_deg: 0}, length: 4.6, width: 1.9}
expect: {min_score: 0.6, must_complete: true}
