scenario: urban_arterial_cruise
description: "arterial at 70 then 50 km/h with traffic in both directions that changes lanes (MOBIL)"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 60
seed: 33
ego: {start: {x: -290, y: -5.25, yaw_deg: 0}, goals: [{x: 40, y: -5.25}]}
actors:
  - {id: t1, type: vehicle, start: {x: -240, y: -1.75, yaw_deg: 0}, goals: [{x: 250, y: -1.75}], speed: 19, initial_speed: 17}
  - {id: t2, type: vehicle, start: {x: -200, y: -5.25, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 16, initial_speed: 15}
  - {id: o1, type: vehicle, start: {x: 200, y: 1.75, yaw_deg: 180}, goals: [{x: -290, y: 1.75}], speed: 14, initial_speed: 13}
  - {id: o2, type: vehicle, start: {x: 120, y: 5.25, yaw_deg: 180}, goals: [{x: -290, y: 5.25}], speed: 13, initial_speed: 13}
expect: {min_score: 0.6, must_complete: true}
