#!/usr/bin/env python3
"""Writes tests/reference/ride_iso_reference.h: three RMS values of the
built-in full car on the isotropic surface (Dodds and Robson: rho = a
K_1(a), a = 2 pi n |y_i - y_j|, w = 2), ISO 8608 class C at 20 m/s, no
band, every contact at its delay.  Nothing is taken from qcar's code: the
car is written here from the parameters of examples/models/full.ini (a
point (x, y) of the body moves z + y phi - x theta), its response by the
closed form (K - w^2 M + j w C)^-1 K_r at each frequency (Gaussian
elimination in complex doubles), Wk from the ISO sections as the standard
writes them, K_1 by mpmath, and

    variance = int G(f) sum_ij rho_ij Re(Y_i conj Y_j) df,   Y_i = H_i e^(-j 2 pi f tau_i)

by 12-point Gauss-Legendre: log panels (20 a decade) from 1e-9 to 0.05
Hz at 40 digits (mpmath's LU: the sum over the pairs cancels there as the
road lifts the car whole, and rho -> 1); panels of 0.05 Hz to 3 Hz (the
heave mode's pole is 0.135 Hz off the axis: 1e-25 of a panel), of 0.25
Hz (under a 27th of the axles' period, 6.93 Hz) up to F1, where every
cross term left is below 1e-13 of the variance; then for the travel and
the tyre load the terms at one delay on log panels to 1e6 Hz, and for
the tyre load G Kt^2 f beyond (its PSD tends to Kt^2 G).  Pure Python:
about ten minutes a row.
Run: python3 tests/reference/ride_iso_reference.py > tests/reference/ride_iso_reference.h
"""
import cmath
import math

import mpmath as mp

m = 16975 / 9.81
ix, iy = 818.0, 3267.0
a, b, tf, tr = 1.189, 1.696, 1.595, 1.631
kf, kr, cf, cr, kt, muf, mur = 17000.0, 19000.0, 1000.0, 1200.0, 180000.0, 35.0, 30.0
v, gd0, n0 = 20.0, 256e-6, 0.1

# DOFs z, phi (roll), theta (pitch), wfl, wfr, wrl, wrr; corners fl, fr, rl, rr
corners = [(a, tf / 2, kf, cf, muf), (a, -tf / 2, kf, cf, muf),
           (-b, tr / 2, kr, cr, mur), (-b, -tr / 2, kr, cr, mur)]
N = 7
M = [[0.0] * N for _ in range(N)]
K = [[0.0] * N for _ in range(N)]
C = [[0.0] * N for _ in range(N)]
Kr = [[0.0] * 4 for _ in range(N)]
M[0][0], M[1][1], M[2][2] = m, ix, iy
for i, (x, y, k, c, mu) in enumerate(corners):
    M[3 + i][3 + i] = mu
    g = [0.0] * N
    g[0], g[1], g[2], g[3 + i] = 1.0, y, -x, -1.0   # suspension: body corner - wheel
    for p in range(N):
        for q in range(N):
            K[p][q] += k * g[p] * g[q]
            C[p][q] += c * g[p] * g[q]
    K[3 + i][3 + i] += kt                            # tyre: wheel - road
    Kr[3 + i][i] = kt
cx = [a, a, -b, -b]
cy = [tf / 2, -tf / 2, tr / 2, -tr / 2]
track = [0, 1, 0, 1]
tau = [(max(cx) - x) / v for x in cx]


def G(f):
    return gd0 * (f / (v * n0)) ** -2 / v


def solve(A, B):
    A = [r[:] for r in A]
    B = [r[:] for r in B]
    n, nr = len(A), len(B[0])
    for k in range(n):
        p = max(range(k, n), key=lambda i: abs(A[i][k]))
        A[k], A[p], B[k], B[p] = A[p], A[k], B[p], B[k]
        for i in range(k + 1, n):
            l = A[i][k] / A[k][k]
            for j in range(k, n):
                A[i][j] -= l * A[k][j]
            for j in range(nr):
                B[i][j] -= l * B[k][j]
    X = [[0j] * nr for _ in range(n)]
    for i in range(n - 1, -1, -1):
        for j in range(nr):
            X[i][j] = (B[i][j] - sum(A[i][q] * X[q][j] for q in range(i + 1, n))) / A[i][i]
    return X


def wk(f):
    """ISO 2631-1 Wk: Hh Hl Ht Hs, Table A.2."""
    s = 2j * math.pi * f
    w1, w2, w3, w4, w5, w6 = (2 * math.pi * x for x in (0.4, 100.0, 12.5, 12.5, 2.37, 3.35))
    q4, q5, q6 = 0.63, 0.91, 0.91
    hh = s * s / (s * s + math.sqrt(2) * w1 * s + w1 * w1)
    hl = w2 * w2 / (s * s + math.sqrt(2) * w2 * s + w2 * w2)
    ht = (1 + s / w3) / (1 + s / (q4 * w4) + s * s / (w4 * w4))
    hs = (1 + s / (q5 * w5) + s * s / (w5 * w5)) / (1 + s / (q6 * w6) + s * s / (w6 * w6)) * (w5 / w6) ** 2
    return hh * hl * ht * hs


def rho(f, dy):
    x = 2 * math.pi * f * dy / v
    return 0.0 if x > 60 else float(x * mp.besselk(1, x))


def psd(f, row, cross=True):
    w = 2 * math.pi * f
    A = [[complex(K[p][q] - w * w * M[p][q], w * C[p][q]) for q in range(N)] for p in range(N)]
    X = solve(A, [[complex(Kr[p][c]) for c in range(4)] for p in range(N)])
    if row == "heave_acc_wk":
        h = [-w * w * X[0][c] * wk(f) for c in range(4)]
    elif row == "travel_rl":
        x, y = corners[2][0], corners[2][1]
        h = [X[0][c] + y * X[1][c] - x * X[2][c] - X[5][c] for c in range(4)]
    else:   # tire_load_rl: kt (z_wrl - r_rl)
        h = [kt * X[5][c] - (kt if c == 2 else 0.0) for c in range(4)]
    Y = [h[c] * cmath.exp(-1j * w * tau[c]) for c in range(4)]
    s = 0.0
    for i in range(4):
        for j in range(4):
            if not cross and tau[i] != tau[j]:
                continue
            r = 1.0 if track[i] == track[j] else rho(f, abs(cy[i] - cy[j]))
            s += r * (Y[i] * Y[j].conjugate()).real
    return G(f) * s


def psd_mp(f, row):
    """psd at 40 digits, for f < 0.05 Hz, where the car lifted whole makes
    the sum over pairs cancel to a few parts in 1e10 (and rho near 1)."""
    with mp.workdps(40):
        f = mp.mpf(f)
        w = 2 * mp.pi * f
        A = mp.matrix(N, N)
        for p in range(N):
            for q in range(N):
                A[p, q] = mp.mpc(K[p][q] - w * w * M[p][q], w * C[p][q])
        X = mp.matrix(N, 4)
        for c in range(4):
            x = mp.lu_solve(A, mp.matrix([Kr[p][c] for p in range(N)]))
            for p in range(N):
                X[p, c] = x[p]
        if row == "heave_acc_wk":
            s = 2j * mp.pi * f
            ww = [2 * mp.pi * mp.mpf(x) for x in ("0.4", "100", "12.5", "12.5", "2.37", "3.35")]
            q4, q5, q6 = mp.mpf("0.63"), mp.mpf("0.91"), mp.mpf("0.91")
            w1, w2, w3, w4, w5, w6 = ww
            wkv = (s * s / (s * s + mp.sqrt(2) * w1 * s + w1 * w1)
                   * w2 * w2 / (s * s + mp.sqrt(2) * w2 * s + w2 * w2)
                   * (1 + s / w3) / (1 + s / (q4 * w4) + s * s / (w4 * w4))
                   * (1 + s / (q5 * w5) + s * s / (w5 * w5)) / (1 + s / (q6 * w6) + s * s / (w6 * w6))
                   * (w5 / w6) ** 2)
            h = [-w * w * X[0, c] * wkv for c in range(4)]
        elif row == "travel_rl":
            x, y = corners[2][0], corners[2][1]
            h = [X[0, c] + y * X[1, c] - x * X[2, c] - X[5, c] for c in range(4)]
        else:
            h = [kt * X[5, c] - (kt if c == 2 else 0) for c in range(4)]
        Y = [h[c] * mp.exp(-1j * w * tau[c]) for c in range(4)]
        tot = mp.mpf(0)
        for i in range(4):
            for j in range(4):
                if track[i] == track[j]:
                    r = 1
                else:
                    x = 2 * mp.pi * f * abs(cy[i] - cy[j]) / v
                    r = x * mp.besselk(1, x)
                tot += r * mp.re(Y[i] * mp.conj(Y[j]))
        return float(gd0 * (f / (v * n0)) ** -2 / v * tot)


X12, W12 = mp.gauss_quadrature(12, "legendre")
X12 = [float(x) for x in X12]
W12 = [float(x) for x in W12]


def panels(edges, fn):
    tot = 0.0
    for lo, hi in zip(edges, edges[1:]):
        c, h = 0.5 * (lo + hi), 0.5 * (hi - lo)
        tot += h * sum(wt * fn(c + h * x) for x, wt in zip(X12, W12))
    return tot


def logedges(lo, hi, per_decade):
    n = max(1, math.ceil(math.log10(hi / lo) * per_decade))
    return [lo * (hi / lo) ** (i / n) for i in range(n + 1)]


def linedges(lo, hi, width):
    n = math.ceil((hi - lo) / width)
    return [lo + (hi - lo) * i / n for i in range(n + 1)]


def variance(row, f1):
    full = lambda f: psd(f, row)
    low = lambda f: psd_mp(f, row)
    var = low(1e-9) * 1e-9
    var += panels(logedges(1e-9, 0.05, 20), low)
    var += panels(linedges(0.05, 3.0, 0.05), full)
    var += panels(linedges(3.0, f1, 0.25), full)
    if row != "heave_acc_wk":
        one = lambda f: psd(f, row, cross=False)
        var += panels(logedges(f1, 1e6, 20), one)
        if row == "tire_load_rl":
            var += one(1e6) * 1e6
    return var


ROWS = [("heave_acc_wk", 1000.0), ("travel_rl", 300.0), ("tire_load_rl", 2000.0)]
print("/* tests/reference/ride_iso_reference.h - written by ride_iso_reference.py: RMS")
print(" * values of the full car on the isotropic surface, class C, 20 m/s. */")
for row, f1 in ROWS:
    print("#define RIDE_ISO_REF_%s %.17g" % (row.upper(), math.sqrt(variance(row, f1))))
