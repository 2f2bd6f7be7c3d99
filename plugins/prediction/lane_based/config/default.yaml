lane_prediction: {rules: de, horizon: 5.0, step: 0.25, max_hypotheses: 4, match_distance: 2.5, match_heading: 0.8,
                  min_probability: 0.05, sigma_offset: 0.8, sigma_heading: 0.3, sigma_yaw_rate: 0.12, preview: 1.5, turn_prior: 0.8,
                  standing_speed: 0.5, braking_memory: 2.0, idm_time_gap: 1.5, idm_accel: 1.5, idm_decel: 2.0, idm_jam: 2.0, max_decel: 8.0,
                  lat_accel: 3.0, leader_lateral: 1.5, stanley_k: 1.0, stanley_soft: 1.0, crosswalk_distance: 3.0,
                  walk_speed: 1.2, track_timeout: 1.0, reserve_objects: 128}
