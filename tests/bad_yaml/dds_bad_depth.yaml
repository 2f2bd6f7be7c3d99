# expect: 3:5 outbound[0] 'mission/status depth=0': depth must be a whole number in 1..1000
components:
  - name: dds
    component: dds_bridge
    params: {domain: 5, outbound: [mission/status depth=0]}
