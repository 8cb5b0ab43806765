config: /abs/base.yaml
set: &fixed
  simulation.t_end: 0.05
parameters:
  - path: links[0].name
    name: link_name
    values: &names ["a,b", "say \"hi\"", plain, '', "x\ny"]
  - path: links[0].force.axial
    values: [0, "{sine: {amplitude: 5, omega: 2}}", '{table: {file: f.csv}}']
  - path: links[0].length.mode
    values: [elastic, rigid, prescribed]
  - path: external_forces
    values: *names
design: grid
metrics: [positive_work.*, negative_work.*, peak_power.M_phi_1]
