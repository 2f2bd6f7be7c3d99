foxglove_ws:
  address: 127.0.0.1
  port: 8765
  topics: [localization/pose, vehicle/state, perception/objects, perception/costmap, planning/trajectory, guards/trajectory, control/command, diagnostics/summary]
  lidar_count: 1
  max_clients: 16
  rate_hz: 100
  page: true
  vehicle: ""
  objects: prediction/objects
  scene_rate_hz: 10
  commands: []
  token: ""
