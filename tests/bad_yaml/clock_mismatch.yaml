# expect: 2:8 the realtime scheduler needs clock: system
clock: simulated
scheduler: {mode: realtime}
components: []
