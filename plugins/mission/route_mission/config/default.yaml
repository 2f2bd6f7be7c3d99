route_mission: {rules: de, lane_change_cost: 10, goal_tolerance: 4.0, arrival_distance: 3.0}
