scenario: urban_bus_bay
description: "the shuttle pulls into the bus bay on street B, then drives on through the roundabout to the north arm"
map: ../maps/urban_right.osm
rules: de
vehicles: [ez10_shuttle]
duration_s: 90
seed: 43
ego: {start: {x: 81.5, y: 18, yaw_deg: 90}, goals: [{x: 84.5, y: 46}, {x: 81.5, y: 200}]}
expect: {min_score: 0.6, must_complete: true}
