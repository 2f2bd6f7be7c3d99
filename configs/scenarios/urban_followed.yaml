scenario: urban_followed
description: "an IDM car follows the ego closely to the red light at junction JB"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 70
seed: 40
ego: {start: {x: -80, y: -5.25, yaw_deg: 0}, speed: 8, goals: [{x: 200, y: -5.25}]}
actors:
  - {id: tail, type: vehicle, start: {x: -95, y: -5.25, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 14, initial_speed: 8, mobil: false}
lights: {programs: [{id: 100000, offset_s: 0, phases: [{state: red, duration_s: 25}, {state: green, duration_s: 60}]}]}
expect: {min_score: 0.6, must_complete: true}
