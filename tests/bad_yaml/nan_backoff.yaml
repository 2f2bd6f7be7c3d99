# expect: 5:45 backoff_ms: '.nan' is not a finite number
components:
  - name: c
    component: example_counter
    on_error: {policy: restart, backoff_ms: .nan}
