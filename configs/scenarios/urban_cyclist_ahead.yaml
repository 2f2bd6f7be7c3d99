scenario: urban_cyclist_ahead
description: "a cyclist rides ahead on a narrow street with oncoming traffic: follow it"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 60
seed: 29
ego: {start: {x: -215, y: 98.5, yaw_deg: 0}, goals: [{x: -118, y: 98.5}]}
actors:
  - {id: bike, type: cyclist, start: {x: -200, y: 98.5, yaw_deg: 0}, goals: [{x: -20, y: 98.5}], speed: 4.5, initial_speed: 4.5}
  - {id: on, type: vehicle, start: {x: -110, y: 101.5, yaw_deg: 180}, goals: [{x: -215, y: 101.5}], speed: 8, initial_speed: 8, trigger_s: 5}
expect: {min_score: 0.6, must_complete: true}
