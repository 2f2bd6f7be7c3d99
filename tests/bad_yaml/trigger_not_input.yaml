# expect: 3:5 trigger on_message 'out' is not one of its inputs (none)
components:
  - name: c
    component: example_counter
    trigger: {on_message: out}
