# Loads the right-hand test town and publishes it on `map`; the runtime's diagnostics
# report the loader. `onestack run configs/town_map.yaml --duration 2`
pipeline: town_map
components:
  - name: map
    component: lanelet2_map_loader
    params: {file: maps/town_right.osm}
