# expect: 3:5 outbound 'maneuver/limits': the topic table does not export onestack.msgs.ManeuverLimits over DDS
components:
  - name: dds
    component: dds_bridge
    params: {domain: 5, outbound: [maneuver/limits]}
