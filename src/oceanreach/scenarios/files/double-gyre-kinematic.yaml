# The benchmark: one vehicle across the kinematic double gyre (an analytic flow).
name: double-gyre-kinematic
description: >-
  Time-optimal route across the kinematic double gyre of Shadden et al. (2005): F = 0.2 from
  (0.3, 0.3) to (1.7, 0.7), released at t0 = 0 (the benchmark).
units: nondimensional
domain:
  x: [0.0, 2.0]
  y: [0.0, 1.0]
  cells: [201, 101]          # nx, ny
flow:
  kind: kinematic-double-gyre
  A: 0.1
  eps: 0.25
  omega: 0.6283185307179586  # 2 pi / 10
vehicles:
  - {name: vehicle, start: [0.3, 0.3], goal: [1.7, 0.7], speed: 0.2, release: 0.0}
planning:
  preset: default            # fast | default | accurate
outputs:
  figure: true
  netcdf: true
