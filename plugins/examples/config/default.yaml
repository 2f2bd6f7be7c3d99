# Defaults of the example components (as `onestack describe example_plugins` prints them).
example_counter: {start: 0, increment: 1, seed: 42, noise_std: 0.0}
example_accumulator: {depth: 8}
example_blob_source: {size: 65536}
