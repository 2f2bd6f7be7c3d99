scenario: mission_infeasible_refused
description: requests the stack cannot drive (a goal off the map, an append off the map) are refused with a reason; the running mission goes on
map: ../maps/town_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 60
seed: 1
ego:
  start: {x: 1.75, y: 30, yaw_deg: 90}
  goals: [{x: 150, y: 118.25}]
  missions:
    - {at_s: 3, id: beyond_the_map, goals: [{x: 900, y: 900}], expect: rejected}
    - {at_s: 6, kind: append, goals: [{x: -900, y: 0}], expect: rejected}
expect: {min_score: 0.6, must_complete: true}
