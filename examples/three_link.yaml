# A three-link leg: thigh, shank and foot hanging from a fixed hip at O, each link able
# to stretch on a stiff axial spring (soft tissue, joint play). The paper's Fig. 4.
#
#   exosim eval examples/three_link.yaml
#
# Segment parameters for a 75 kg, 1.75 m adult after D. A. Winter, "Biomechanics and
# Motor Control of Human Movement" (4th ed., 2009), Table 4.1, rounded:
#
#   segment  mass / body mass  length / height  COM / length  radius of gyration / length
#   thigh    0.100             0.245            0.433         0.323
#   shank    0.0465            0.246            0.433         0.302
#   foot     0.0145            (ankle-toe 0.2 m) 0.50         0.475
#
# inertia = mass * (radius of gyration)^2, about the COM.
#
# The coordinates are absolute, not joint angles: each link's phi (azimuth, from the x
# axis) and psi (elevation above the horizontal plane) are measured in the fixed frame.
# So the knee angle is the difference of the thigh's and the shank's psi, and a force
# `psi` is the generalized force conjugate to that link's own psi.
# psi = -pi/2 (straight down) is the one pose where phi is undefined; the pose below
# keeps every link away from it. Keys: docs/config.md.

schema_version: 1
gravity: [0, 0, -9.81]        # m/s^2, z up

links:
  - name: thigh
    parent: base              # the hip, at the fixed point O
    mass: 7.5                 # kg
    inertia: 0.145            # kg m^2
    com_ratio: 0.433
    rest_length: 0.43         # m
    stiffness: 1.0e5          # N/m
    damping: 50.0             # N s/m
    initial:
      phi: 0.1                # rad: the leg is turned slightly out of the x-z plane
      psi: -1.2               # rad: 21 degrees forward of straight down
      length: 0.431           # m: stretched by 1 mm
      phi_rate: 0.2           # rad/s
      psi_rate: 1.5           # rad/s: swinging forward
    force:
      psi: 15.0               # N m: a hip actuator lifting the thigh

  - name: shank
    parent: thigh             # the knee, at the thigh's distal end (the default: previous link)
    mass: 3.49
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43
    stiffness: 1.0e5
    damping: 50.0
    initial:
      phi: 0.05
      psi: -1.45              # nearer vertical than the thigh: the knee is flexed
      psi_rate: -2.0
      # length defaults to rest_length, the rates to 0

  - name: foot
    parent: shank             # the ankle
    mass: 1.09
    inertia: 0.0098
    com_ratio: 0.5
    rest_length: 0.20
    stiffness: 1.0e5
    damping: 50.0
    initial:
      psi: -0.15              # pointing forward, toes slightly down
      psi_rate: 0.5
