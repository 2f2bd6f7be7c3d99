scenario: urban_parked_oncoming
description: "a car parked half on the parking strip takes 1.3 m of the ego's lane on a two-lane street (3 m lanes, dashed centre line) with oncoming traffic: wait for a gap, then pass it across the centre line"
map: ../../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 50
seed: 41
ego: {start: {x: -88, y: 98.5, yaw_deg: 0}, goals: [{x: -30, y: 98.5}]}
actors:
  - {id: parked, type: parked_car, start: {x: -60, y: 97.4, yaw_deg: 0}, length: 4.6, width: 1.8}
  - {id: on1, type: vehicle, start: {x: -30, y: 101.5, yaw_deg: 180}, goals: [{x: -215, y: 101.5}], speed: 8, initial_speed: 8}
  - {id: on2, type: vehicle, start: {x: -30, y: 101.5, yaw_deg: 180}, goals: [{x: -215, y: 101.5}], speed: 8, initial_speed: 8, trigger_s: 5}
expect: {min_score: 0.6, must_complete: true}
