# Section 5.2 of the paper: nine vehicles in the jet leaving a strait, among three moving
# forbidden regions; planned once avoiding them and once ignoring them.
name: strait-obstacles
description: >-
  Section 5.2: nine vehicles (F = 0.2) released at t = 6 from (1, 1/3) in the jet leaving a
  strait (ocean model, Re = 250), with and without three westward moving forbidden discs.
units: nondimensional        # lengths in channel widths H, times in H / U
flow:
  kind: ocean-model
  config: strait             # 660 x 60 cells for n = 60; cached after the first run
  parameters: {n: 60, re: 250.0}
  t_end: 20.0
  save_every: 0.05
# no domain: plan on the model's own cells and land
vehicles:
  - {name: vehicle-1, start: [1.0, 0.3333333333333333], goal: [1.0, 0.1], speed: 0.2, release: 6.0}
  - {name: vehicle-2, start: [1.0, 0.3333333333333333], goal: [1.0, 0.9], speed: 0.2, release: 6.0}
  - {name: vehicle-3, start: [1.0, 0.3333333333333333], goal: [2.0, 0.2], speed: 0.2, release: 6.0}
  - {name: vehicle-4, start: [1.0, 0.3333333333333333], goal: [2.0, 0.8], speed: 0.2, release: 6.0}
  - {name: vehicle-5, start: [1.0, 0.3333333333333333], goal: [3.0, 0.3], speed: 0.2, release: 6.0}
  - {name: vehicle-6, start: [1.0, 0.3333333333333333], goal: [3.0, 0.7], speed: 0.2, release: 6.0}
  - {name: vehicle-7, start: [1.0, 0.3333333333333333], goal: [4.0, 0.3], speed: 0.2, release: 6.0}
  - {name: vehicle-8, start: [1.0, 0.3333333333333333], goal: [4.0, 0.7], speed: 0.2, release: 6.0}
  - {name: vehicle-9, start: [1.0, 0.3333333333333333], goal: [5.0, 0.5], speed: 0.2, release: 6.0}
obstacles:
  - name: top
    shape: {kind: circle, radius: 0.15}
    motion: {kind: constant-velocity, position: [6.5, 0.75], velocity: [-0.85, 0.0], t0: 6.0}
  - name: middle
    shape: {kind: circle, radius: 0.15}
    motion: {kind: constant-velocity, position: [5.0, 0.5], velocity: [-0.88, 0.0], t0: 6.0}
  - name: bottom
    shape: {kind: circle, radius: 0.15}
    motion: {kind: constant-velocity, position: [3.5, 0.25], velocity: [-0.75, 0.0], t0: 6.0}
planning:
  preset: default
  t_max: 20.0                # latest arrival
  compare_blind: true        # also plan ignoring the obstacles (routes "-blind")
  unreachable: skip          # report goals not reached by t_max instead of stopping
outputs:
  figure: true
  animation: true
  frames: 48
