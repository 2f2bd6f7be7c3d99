route_mission: {rules: de, lane_change_cost: 10, goal_tolerance: 4.0, arrival_distance: 3.0, tree: "", max_pose_age: 0.5,
                max_position_sigma: 2.0, require_diagnostics: false, diagnostics_ignore: []}
