links:
  - mass: 1
,
