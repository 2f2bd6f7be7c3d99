# expect: 3:5 outbound[0] 'localization/pose relaible': unknown option 'relaible'
components:
  - name: dds
    component: dds_bridge
    params: {domain: 5, outbound: ["localization/pose relaible"]}
