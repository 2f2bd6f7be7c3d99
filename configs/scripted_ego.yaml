# The judge without the stack: the ego drives the scenario's `ego.script` (sim_scripted_ego),
# the world and the judge run as in the closed loop. Used by the judge's tests; by hand:
#   onestack scenario run SCENARIO.yaml --pipeline configs/scripted_ego.yaml
pipeline: scripted_ego
clock: simulated
scheduler: {mode: deterministic}
log_level: warn
components:
  - {name: map, component: lanelet2_map_loader, params: {file: maps/town_right.osm}}
  - {name: ego, component: sim_scripted_ego, params: {scenario: scenarios/lane_follow_curve.yaml}}
  - {name: sim_world, component: sim_world, params: {scenario: scenarios/lane_follow_curve.yaml}}
  - {name: judge, component: sim_judge, params: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml, report_dir: ../scenario-reports/manual}}
