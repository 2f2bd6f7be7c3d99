# expect: 5:14 hung_ms = 1e-9 is below a nanosecond
components:
  - name: c
    component: example_counter
    hung_ms: 1e-9
