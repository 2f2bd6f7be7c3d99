lanelet2_map_loader: {file: ../../../configs/maps/town_right.osm, projection: auto}
