# expect: 6:1 duplicate key 'log_level' (first at line 2)
log_level: info
components:
  - name: c
    component: example_counter
log_level: debug
