# `scenario` and `vehicle` are filled in by `onestack scenario run`; paths are relative to the pipeline file.
sim_vehicle: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml, rate_hz: 100}
sim_world: {scenario: scenarios/lane_follow_curve.yaml, rate_hz: 20, ego_length: 4.6}
sim_gnss_imu: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml, gnss_outages_s: [], imu_rate_hz: 100}
sim_lidar: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml}
ground_truth_perception: {range: 80}
sim_mission_request: {scenario: scenarios/lane_follow_curve.yaml}
sim_judge: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml, report_dir: "", rate_hz: 10}
