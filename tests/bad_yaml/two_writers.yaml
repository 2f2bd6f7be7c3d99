# expect: 4:5 topic 'out' has two writers: 'a' and 'b'
components:
  - {name: a, component: example_counter}
  - {name: b, component: example_thrower}
