# expect: 5:45 backoff_ms must be >= 0
components:
  - name: c
    component: example_counter
    on_error: {policy: restart, backoff_ms: .nan}
