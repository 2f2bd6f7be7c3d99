scenario: urban_gnss_float
description: "arterial drive with the GNSS falling to RTK float (0.5 m) for 10 s and a 4 s outage"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 50
seed: 46
ego: {start: {x: -290, y: -5.25, yaw_deg: 0}, goals: [{x: 40, y: -5.25}]}
sensors: {gnss_float_s: [8, 18], gnss_outages_s: [22, 26], gnss_float_noise_m: 0.5}
expect: {min_score: 0.6, must_complete: true}
