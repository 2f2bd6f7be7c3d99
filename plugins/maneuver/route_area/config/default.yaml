route_area: {rules: de, widen_to_neighbours: true, max_speed: 16.7, amber_decel: 3.0, lookahead: 150}
