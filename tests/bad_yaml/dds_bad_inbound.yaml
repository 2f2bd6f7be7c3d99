# expect: 3:5 inbound 'localization/pose': only mission/request and operator/command are taken in from DDS
components:
  - name: dds
    component: dds_bridge
    params: {domain: 5, inbound: [localization/pose]}
