scenario: pedestrian_crosswalk
description: northbound across the intersection; pedestrians cross the crosswalk on the north arm one after another
map: ../maps/town_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 90
seed: 3
ego:
  start: {x: 1.75, y: -120, yaw_deg: 90}
  goals: [{x: 1.75, y: 70}]
actors:
  - {id: walker_1, type: pedestrian, path: [{x: -6, y: 24}, {x: 6, y: 24}], speed: 1.0, trigger_s: 12}
  - {id: walker_2, type: pedestrian, path: [{x: 6, y: 24.5}, {x: -6, y: 24.5}], speed: 1.2, trigger_s: 24}
  - {id: walker_3, type: pedestrian, path: [{x: -6, y: 23.5}, {x: 6, y: 23.5}], speed: 0.9, trigger_s: 34}
expect: {min_score: 0.6, must_complete: true}
