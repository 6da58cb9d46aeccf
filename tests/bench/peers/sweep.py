#!/usr/bin/env python3
"""The sweep's peer: what a vectorised NumPy/SciPy script does for many
designs.  Modes: the eigenvalues of 10^5 stacked 4 x 4 state matrices in
one numpy.linalg.eigvals call (natural frequencies and damping ratios of
every pole), the issue's reference for 10^5 designs as a whole process.
Ride metrics: SciPy's solve_continuous_lyapunov has no stacked form, so
it is timed over a loop of designs (the car alone, without Wk) and
reported per design.  Designs: uniform in the issue's ranges, drawn by
NumPy (not qcar's generator: the cost, not the values, is compared).
  usage: sweep.py [N] [N_LYAPUNOV]   (default 100000 and 2000)"""
import sys
import time

import numpy as np
import scipy.linalg

n = int(sys.argv[1]) if len(sys.argv) > 1 else 100000
n_lyap = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
rng = np.random.default_rng(1)
m1 = rng.uniform(20, 200, n)
m2 = rng.uniform(100, 2000, n)
k = rng.uniform(5e3, 2e5, n)
c = rng.uniform(0, 2e4, n)
kt = rng.uniform(5e4, 1e6, n)

t0 = time.perf_counter()
a = np.zeros((n, 4, 4))
a[:, 0, 2] = 1.0
a[:, 1, 3] = 1.0
a[:, 2, 0] = -(k + kt) / m1
a[:, 2, 1] = k / m1
a[:, 2, 2] = -c / m1
a[:, 2, 3] = c / m1
a[:, 3, 0] = k / m2
a[:, 3, 1] = -k / m2
a[:, 3, 2] = c / m2
a[:, 3, 3] = -c / m2
lam = np.linalg.eigvals(a)
wn = np.abs(lam)
fn = wn / (2 * np.pi)
zeta = -lam.real / wn
t1 = time.perf_counter()

# The car with tire deflection and travel as states, driven by white road
# velocity (class C at 20 m/s), one Lyapunov solve per design.
gv = 4 * np.pi**2 * 0.1**2 * 256e-6 * 20.0
t2 = time.perf_counter()
acc = np.empty(n_lyap)
for i in range(n_lyap):
    # x = (z1 - q, z2 - z1, z1', z2')
    A = np.array([[0, 0, 1, 0],
                  [0, 0, -1, 1],
                  [-kt[i] / m1[i], k[i] / m1[i], -c[i] / m1[i], c[i] / m1[i]],
                  [0, -k[i] / m2[i], c[i] / m2[i], -c[i] / m2[i]]])
    B = np.array([[-1.0], [0], [0], [0]])
    P = scipy.linalg.solve_continuous_lyapunov(A, -(gv / 2) * (B @ B.T))
    crow = A[3]
    acc[i] = np.sqrt(crow @ P @ crow)
t3 = time.perf_counter()
print("NumPy eigvals, %d designs stacked: %.1f ms (%.2f us per design), %d poles"
      % (n, 1e3 * (t1 - t0), 1e6 * (t1 - t0) / n, fn.size))
if n_lyap:
    print("SciPy solve_continuous_lyapunov, the car without Wk, %d designs in a loop: "
          "%.1f ms (%.1f us per design)" % (n_lyap, 1e3 * (t3 - t2), 1e6 * (t3 - t2) / n_lyap))
