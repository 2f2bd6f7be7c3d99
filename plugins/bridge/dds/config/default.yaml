dds_bridge:
  domain: -1
  outbound: [localization/pose, vehicle/state, mission/status, mission/route, planning/trajectory, diagnostics/summary]
  inbound: [mission/request, operator/command]
  queue_depth: 3
  inbox_depth: 32
  rate_hz: 100
  shared_memory: true
  interfaces: []
  max_goals: 64
  participant: onestack
