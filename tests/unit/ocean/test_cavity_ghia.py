"""Lid-driven cavity at Re = 100 against Ghia, Ghia & Shin (1982), Tables I and II.

Grid 64 x 64, CFL 0.5 (dt = 1/256), run from rest to t = 20: the last 5 time units change u by
8e-5 (steady to that level). Measured max deviations from the tables (17 points each): 0.0045
in u along x = 0.5, 0.0083 in v along y = 0.5; on 32 x 32 (t = 30) they are 0.0043 and 0.0072,
so the deviation is not discretisation error of this model (the 32 -> 64 change is about
0.002) but mostly the tables' own: grid-converged solutions (e.g. 1024^2, Marchi et al. 2009)
have min v = -0.2538 where Ghia's table gives -0.2453. The tolerances are the measured
deviations rounded up by ~20 %.
"""

import numpy as np

from oceanreach.ocean import cavity

# Ghia et al. (1982), Table I, Re = 100: u along the vertical centre line x = 0.5
Y = np.array([1.0000, 0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000,
              0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547, 0.0000])
U = np.array([1.00000, 0.84123, 0.78871, 0.73722, 0.68717, 0.23151, 0.00332, -0.13641, -0.20581,
              -0.21090, -0.15662, -0.10150, -0.06434, -0.04775, -0.04192, -0.03717, 0.00000])
# Table II, Re = 100: v along the horizontal centre line y = 0.5
X = np.array([1.0000, 0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5000,
              0.2344, 0.2266, 0.1563, 0.0938, 0.0781, 0.0703, 0.0625, 0.0000])
V = np.array([0.00000, -0.05906, -0.07391, -0.08864, -0.10313, -0.16914, -0.22445, -0.24533,
              0.05454, 0.17527, 0.17507, 0.16077, 0.12317, 0.10890, 0.10091, 0.09233, 0.00000])

N = 64


def test_cavity_re100_matches_ghia():
    model = cavity(100.0, N)
    model.run(15.0)
    before = model.state.u.copy()
    model.run(20.0)
    assert np.abs(model.state.u - before).max() < 2e-4  # steady enough: measured 8e-5
    grid, state = model.grid, model.state
    # u faces at x = 0.5 are column N/2; v faces at y = 0.5 are row N/2; walls at the ends
    u_line = np.concatenate([[0.0], state.u[:, N // 2], [1.0]])
    y_line = np.concatenate([[0.0], grid.yc, [1.0]])
    v_line = np.concatenate([[0.0], state.v[N // 2], [0.0]])
    x_line = np.concatenate([[0.0], grid.xc, [1.0]])
    err_u = np.abs(np.interp(Y, y_line, u_line) - U).max()
    err_v = np.abs(np.interp(X, x_line, v_line) - V).max()
    print(f"cavity Re=100 {N}x{N}: max |u - Ghia| = {err_u:.4f}, max |v - Ghia| = {err_v:.4f}")
    assert err_u < 0.0055
    assert err_v < 0.010
