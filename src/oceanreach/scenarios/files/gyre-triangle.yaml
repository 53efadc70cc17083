# Section 5.1 of the paper: formation control in the wind-driven double gyre.
name: gyre-triangle
description: >-
  Section 5.1: a leader and two followers keeping an equilateral triangle in the wind-driven double gyre (ocean model, spun up from rest,
  released at t = 0.05), F = 20, (0.2, 0.2) to (0.8, 0.8), N = 3 (--set N=11 or 15).
units: nondimensional        # lengths in basin sides
flow:
  kind: ocean-model
  config: double_gyre        # 64 x 64, Re = 150, beta = 1e3, a = 1e3; cached
  parameters: {n: 64}
  t_end: 0.15
  save_every: 0.001
domain:
  x: [0.0, 1.0]
  y: [0.0, 1.0]
  cells: [128, 128]
  land: none
formations:
  - name: triangle
    leader: {name: leader, start: [0.2, 0.2], goal: [0.8, 0.8], speed: 20.0, release: 0.05}
    followers:                 # in the polygon's cyclic order after the leader
      - {name: follower-1, start: [0.25, 0.2]}
      - {name: follower-2, start: [0.225, 0.2433012701892219]}
    score: {kind: regular-polygon, lambda_side: 1.0, lambda_angle: 0.0}
    N: 3                       # optimisations along the leader's mission
    d_min: 0.0
    d_max: 0.15                # every pair within this distance at the optimisation times
    baseline: true             # also the local predictor-corrector scheme (Appendix B)
planning:
  preset: default
outputs:
  figure: true
