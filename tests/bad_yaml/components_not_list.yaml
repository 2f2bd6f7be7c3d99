# expect: 2:13 'components' must be a list
components: {a: 1}
