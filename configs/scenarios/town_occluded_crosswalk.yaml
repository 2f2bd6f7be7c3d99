scenario: town_occluded_crosswalk
description: "a pedestrian walks onto the crosswalk from behind a parked van on the north arm"
map: ../maps/town_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 60
seed: 49
ego: {start: {x: 1.75, y: -60, yaw_deg: 90}, goals: [{x: 1.75, y: 70}]}
actors:
  - {id: van, type: parked_car, start: {x: 5, y: 17, yaw_deg: 90}, length: 5.5, width: 2, height: 2.6}
  - {id: walker, type: pedestrian, path: [{x: 6.5, y: 24}, {x: -6, y: 24}], speed: 1.2, trigger_ego_within_m: 30}
lights: {default: green}
expect: {min_score: 0.6, must_complete: true}
