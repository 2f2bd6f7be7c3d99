# expect: 5:18 deadline_ms must not exceed hung_ms
components:
  - name: c
    component: example_counter
    deadline_ms: 500
    hung_ms: 200
