# expect: 2:1 a pipeline file must be a YAML map
- just
- a list
