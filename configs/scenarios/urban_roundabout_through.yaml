scenario: urban_roundabout_through
description: "enter the roundabout from the west arm and leave by the east arm"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 60
seed: 30
ego: {start: {x: 0, y: 98.5, yaw_deg: 0}, goals: [{x: 160, y: 98.5}]}
expect: {min_score: 0.6, must_complete: true}
