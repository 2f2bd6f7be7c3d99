scenario: red_light_stop_left
description: left-hand traffic (GB rules), westbound on the avenue, red light for 45 s
map: ../maps/town_left.osm
rules: gb
vehicles: [cocar, ez10_shuttle]
duration_s: 90
seed: 8
ego:
  start: {x: 200, y: -5.25, yaw_deg: 180}
  goals: [{x: -100, y: -5.25}]
lights:
  programs:
    - {id: 100000, phases: [{state: red, duration_s: 45}, {state: green, duration_s: 120}]}
expect: {min_score: 0.6, must_complete: true}
