# file is relative to the pipeline file that uses the loader
lanelet2_map_loader: {file: maps/town_right.osm, projection: auto, fail_on_errors: false}
