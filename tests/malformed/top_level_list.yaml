# expect: <top level>: must be a map, got a list of 2 items
- name: a
- name: b
