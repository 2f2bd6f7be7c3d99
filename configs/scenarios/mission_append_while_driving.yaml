scenario: mission_append_while_driving
description: the fleet appends a second goal while the vehicle drives to the first (route kept, extended from its end)
map: ../maps/town_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 60
seed: 1
ego:
  start: {x: 1.75, y: 30, yaw_deg: 90}
  goals: [{x: 90, y: 118.25}]
  missions:
    - {at_s: 5, kind: append, goals: [{x: 150, y: 118.25}], expect: accepted}
expect: {min_score: 0.6, must_complete: true}
