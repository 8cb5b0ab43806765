# One link of variable length hanging from the fixed point O: the paper's Fig. 3.
#
#   exosim eval examples/one_link.yaml
#
# A uniform 1 kg rod, 0.5 m long at rest, on a stiff axial spring: a spherical pendulum
# whose length can stretch. Every key is described in docs/config.md.
#
# Coordinates of a link (all angles in radians):
#   phi  azimuth: the angle of the rod's projection on the horizontal plane XOY,
#        measured from the x axis, counter-clockwise seen from above;
#   psi  elevation of the rod above XOY (psi < 0: below it; psi = -pi/2 hangs straight
#        down, a pose where phi is undefined, so start away from psi = +-pi/2);
#   l    the current length; the extension is l - rest_length (positive = stretched).

schema_version: 1

gravity: [0, 0, -9.81]        # m/s^2; the default, written out here to show the key

links:
  - name: rod                 # optional; defaults to link1, link2, ...
    parent: base              # attached to the fixed point O (the default for the first link)
    mass: 1.0                 # kg
    inertia: 0.0208333333333333   # kg m^2, about the COM, across the rod: m l^2 / 12
    com_ratio: 0.5            # the COM is at com_ratio * l from the proximal joint (O)
    rest_length: 0.5          # m, the unstretched length
    stiffness: 1.0e4          # N/m: axial natural frequency sqrt(k / (m n^2)) = 200 rad/s
    damping: 2.0              # N s/m, axial viscous damping
    initial:
      phi: 0.0                # rad
      psi: -1.0               # rad: 57 degrees below the horizontal
      length: 0.51            # m: stretched by 1 cm (default: rest_length)
      phi_rate: 2.0           # rad/s: swinging round the vertical, like a conical pendulum
      psi_rate: 0.0           # rad/s
      length_rate: 0.0        # m/s
    force:                    # generalized forces, constant; all default to 0
      phi: 0.0                # N m, conjugate to phi
      psi: 0.0                # N m, conjugate to psi
      axial: 0.0              # N, along the rod (a linear actuator's force)
