mcap_recorder:
  file: trip.mcap
  topics: [localization/pose, vehicle/state, perception/objects, planning/trajectory, guards/trajectory, control/command]
  lidar_count: 1
  compression: zstd
  chunk_size: 1024
  chunk_duration: 1.0
  max_file_size: 0
  max_file_duration: 0
  queue_depth: 256
  max_held: 2
  reader_depth: 16
  on_full: drop
  recording: true
  rate_hz: 100
mcap_player:
  file: trip.mcap
  topics: [localization/pose]
  rate_hz: 100
