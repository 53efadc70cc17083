# Section 5.3.1 of the paper: two groups of three vehicles keeping equilateral triangles while
# their leaders cross the Philippine Archipelago, in the embedded synthetic ocean.
name: philippines-formation
description: >-
  Section 5.3: two groups of three (south, 27 cm/s; north, 54 cm/s) keeping equilateral
  triangles (d_max = 20 km, N = 15, checked along each interval, leaders regrouping the others,
  vehicles ahead slowing to 95 or 90 % of their speed)
  while their leaders go to 8°46'N 120°18'E, on a 3 km grid with the GSHHG coastline in the
  synthetic Philippine ocean model.
units: SI
start_date: 2009-02-05T00:00:00Z
domain:
  lon: [117.0, 130.0]
  lat: [5.0, 18.0]
  resolution: 3 km
  coastline: f
flow:
  kind: ocean-model
  config: philippines
formations:
  - name: south
    leader: {name: leader, start: "9°57'N 129°3'E", goal: "8°46'N 120°18'E", speed: 27 cm/s}
    followers:                         # in the triangle's cyclic order after the leader
      - {name: follower-1, start: "9°47'N 129°2'E"}
      - {name: follower-2, start: "9°52'N 129°11'E"}
    score: {kind: regular-polygon, lambda_side: 1.0, lambda_angle: 0.0}
    N: 15
    d_max: 20 km
    along: 8                           # the bounds and γ checked at 8 times inside each interval
    regroup: true                      # the leader waits (Remark 8) when the others cannot keep up
    slow: [0.95, 0.9]                  # a vehicle ahead may go at 95 or 90 % of its speed (Remark 3)
  - name: north
    leader: {name: leader, start: "17°7'N 124°54'E", goal: "8°46'N 120°18'E", speed: 54 cm/s}
    followers:
      - {name: follower-1, start: "17°0'N 124°54'E"}
      - {name: follower-2, start: "17°3'N 125°0'E"}
    score: {kind: regular-polygon, lambda_side: 1.0, lambda_angle: 0.0}
    N: 15
    d_max: 20 km
    along: 8
    regroup: true
    slow: [0.95, 0.9]
planning:
  preset: default
  max_step: 5 min
  t_max: 44 days
outputs:
  figure: true
