scenario: urban_lead_emergency_brake
description: "the lead car brakes at 6 m/s^2 to a standstill"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 50
seed: 37
ego: {start: {x: -280, y: -5.25, yaw_deg: 0}, speed: 10, goals: [{x: 40, y: -5.25}]}
actors:
  - {id: lead, type: vehicle, start: {x: -255, y: -5.25, yaw_deg: 0}, goals: [{x: 250, y: -5.25}], speed: 14, initial_speed: 12, brake: {at_s: 10, decel: 6}, mobil: false}
expect: {min_score: 0.6, must_complete: false, reference_progress_m: 120}
