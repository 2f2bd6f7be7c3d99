# expect: 3:5 outbound 'map': no DDS mapping for onestack.map.LaneletMap
components:
  - name: dds
    component: dds_bridge
    params: {domain: 5, outbound: [map]}
