scenario: urban_red_light_queue
description: "a queue of two cars stops at JB's red light ahead of the ego"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 80
seed: 48
ego: {start: {x: -40, y: -5.25, yaw_deg: 0}, goals: [{x: 200, y: -5.25}]}
actors:
  - {id: q1, type: vehicle, start: {x: 40, y: -5.25, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 8, initial_speed: 6, mobil: false}
  - {id: q2, type: vehicle, start: {x: 25, y: -5.25, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 8, initial_speed: 6, mobil: false}
lights: {programs: [{id: 100000, offset_s: 0, phases: [{state: red, duration_s: 30}, {state: green, duration_s: 60}]}]}
expect: {min_score: 0.6, must_complete: true}
