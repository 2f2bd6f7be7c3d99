# expect: 4:12 component name 'c' is used twice
components:
  - {name: c, component: example_counter}
  - {name: c, component: example_accumulator}
