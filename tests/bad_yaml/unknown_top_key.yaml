# expect: 2:1 unknown key 'schedular' in the pipeline file
schedular: {mode: realtime}
components: []
