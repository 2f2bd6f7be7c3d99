# expect: 2:38 scheduler.threads must be in [1, 64]
scheduler: {mode: realtime, threads: 0}
clock: system
components: []
