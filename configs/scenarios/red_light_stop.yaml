scenario: red_light_stop
description: eastbound on the avenue, the intersection light is red for 45 s; stop at the line, go on green
map: ../maps/town_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 90
seed: 2
ego:
  start: {x: -200, y: -5.25, yaw_deg: 0}
  goals: [{x: 100, y: -5.25}]
lights:
  default: green
  programs:
    - {id: 100000, phases: [{state: red, duration_s: 45}, {state: green, duration_s: 120}]}
expect: {min_score: 0.6, must_complete: true}
