---
schema_version: 1
links:
  - name: x
    initial: {phi: .inf, psi: 0x10}
...
---
links: []
