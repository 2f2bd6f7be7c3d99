# expect: 5:1 YAML syntax error
components:
  - {name: a, component: example_counter

