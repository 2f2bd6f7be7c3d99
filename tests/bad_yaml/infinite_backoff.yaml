# expect: 5:45 backoff_ms must be finite and at most 86400000
components:
  - name: c
    component: example_counter
    on_error: {policy: restart, backoff_ms: .inf}
