# expect: 3:5 component entry has no 'name'
components:
  - component: example_counter
