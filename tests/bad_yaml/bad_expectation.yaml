# expect: 3:19 unknown key 'rate' in topic expectations
topics:
  counter/value: {rate: 10}
components:
  - {name: c, component: example_counter, remap: {out: counter/value}}
