description: "the ambient term Ka·Ia[0] added once, not Ka·Ia[i] per light"
expect: fail
family: accumulation
hint: "looks like only light 0's ambient is added: every light adds its own Ka·Ia[i]"
