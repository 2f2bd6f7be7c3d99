scenario: urban_narrow_parked
description: "narrow two-way street (3 m lanes, 30 km/h) lined with parked cars on both sides; drive its length"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 40
seed: 21
ego: {start: {x: -98.5, y: 18, yaw_deg: 90}, goals: [{x: -98.5, y: 88}]}
actors:
  - {id: p0, type: parked_car, start: {x: -95.75, y: 26, yaw_deg: 90}, length: 4.5, width: 1.8}
  - {id: p1, type: parked_car, start: {x: -104.25, y: 35, yaw_deg: 90}, length: 4.5, width: 1.8}
  - {id: p2, type: parked_car, start: {x: -95.75, y: 44, yaw_deg: 90}, length: 4.5, width: 1.8}
  - {id: p3, type: parked_car, start: {x: -104.25, y: 53, yaw_deg: 90}, length: 4.5, width: 1.8}
  - {id: p4, type: parked_car, start: {x: -95.75, y: 62, yaw_deg: 90}, length: 4.5, width: 1.8}
  - {id: p5, type: parked_car, start: {x: -104.25, y: 71, yaw_deg: 90}, length: 4.5, width: 1.8}
  - {id: p6, type: parked_car, start: {x: -95.75, y: 80, yaw_deg: 90}, length: 4.5, width: 1.8}
expect: {min_score: 0.6, must_complete: true}
