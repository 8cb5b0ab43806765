#shard 1/1
config: base.yaml
parameters:
  - path: links[0].mass
    range: {from: 0.5, to: 2.5, steps: 3}
  - path: gravity
    values: ["[0, 0, -9.81]", "[0, 0, -1.62]"]
  - path: links[0].initial.psi
    range: {from: -1.5, to: -0.5, steps: 2}
