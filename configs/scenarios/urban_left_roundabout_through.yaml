scenario: urban_left_roundabout_through
description: "enter the roundabout from the west arm and leave by the east arm (left-hand traffic)"
map: ../maps/urban_left.osm
rules: gb
vehicles: [cocar, ez10_shuttle]
duration_s: 60
seed: 130
ego: {start: {x: 0, y: 98.5, yaw_deg: -180}, goals: [{x: -160, y: 98.5}]}
expect: {min_score: 0.6, must_complete: true}
