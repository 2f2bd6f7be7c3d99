scenario: town_overtake_cyclist
description: "a cyclist rides at 16 km/h in the avenue's outer lane; a car comes up fast in the inner lane; let it pass, then overtake the cyclist through the inner lane with 1.5 m of clearance"
map: ../../maps/town_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 50
seed: 44
ego: {start: {x: -240, y: -5.25, yaw_deg: 0}, goals: [{x: -40, y: -5.25}]}
actors:
  - {id: bike, type: cyclist, start: {x: -205, y: -6.05, yaw_deg: 0}, goals: [{x: 200, y: -6.05}], speed: 4.5, initial_speed: 4.5, mobil: false}
  - {id: behind, type: vehicle, start: {x: -300, y: -1.75, yaw_deg: 0}, goals: [{x: 200, y: -1.75}], speed: 13, initial_speed: 13, mobil: false}
expect: {min_score: 0.6, must_complete: true}
