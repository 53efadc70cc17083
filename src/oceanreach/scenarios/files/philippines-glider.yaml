# Section 5.3.2 of the paper: a glider crossing the Philippine Archipelago among two patrolling
# forbidden regions, in the embedded synthetic ocean (not the paper's MSEAS re-analysis).
name: philippines-glider
description: >-
  Section 5.3: a glider (25 cm/s) from 9°54'N 129°5'E to 7°46'N 121°32'E and to 8°0'N
  121°23'E through the Philippine Archipelago (3 km grid, GSHHG coastline, synthetic ocean
  model with the NEC, Kuroshio, Mindanao Current, NE monsoon and M2 tide), with and without two
  forbidden discs (30 km) patrolling at 50 cm/s.
units: SI
start_date: 2009-02-05T00:00:00Z     # the date of t = 0 (the end of the model's spin-up)
domain:
  lon: [117.0, 130.0]
  lat: [5.0, 18.0]
  resolution: 3 km
  coastline: f                     # GSHHG full resolution (the truth every route is checked on)
flow:
  kind: ocean-model
  config: philippines              # 10 km model, 45 days of hourly snapshots; cached
  # or, with a current file of your own (Copernicus Marine, HYCOM, CF):
  # kind: currents
  # path: cmems_philippines.nc
  # depth: [0 m, 400 m]
vehicles:
  - {name: glider, start: "9°54'N 129°5'E", goal: "7°46'N 121°32'E", speed: 25 cm/s, release: 0 days}
  - {name: glider-b, start: "9°54'N 129°5'E", goal: "8°0'N 121°23'E", speed: 25 cm/s, release: 0 days}
obstacles:
  - name: east-patrol
    shape: {kind: circle, radius: 30 km}
    motion: {kind: patrol, points: ["13°37'N 125°42'E", "9°23'N 128°8'E"], speed: 50 cm/s, start: 0}
  - name: sulu-patrol
    shape: {kind: circle, radius: 30 km}
    motion: {kind: patrol, points: ["10°17'N 120°59'E", "8°26'N 122°6'E"], speed: 50 cm/s, start: 0}
planning:
  preset: default
  max_step: 5 min                  # as the paper; the CFL step alone changes the arrival by 0.2 %
  t_max: 44 days
  compare_blind: true              # also the routes ignoring the patrols ("-blind")
outputs:
  figure: true
  animation: true
  frames: 60
