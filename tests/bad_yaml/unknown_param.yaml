# expect: 8:7 unknown parameter 'noise' (known: start, increment, seed, noise_std)
pipeline: bad
components:
  - name: counter
    component: example_counter
    params:
      seed: 1
      noise: 0.3
