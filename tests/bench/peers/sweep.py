#!/usr/bin/env python3
"""The sweep's peer: what a vectorised NumPy script does for many designs,
the columns of `qcar sweep` (doc/theory-road.md, section 4): the body and
wheel-hop modes (natural frequency, damping ratio) and the six ride
metrics, Wk included, on the ISO 8608 class C road at 20 m/s.

Modes: numpy.linalg.eigvals of the stacked 4 x 4 state matrices, each
oscillatory pair labelled by the body's share of its kinetic energy as
qcar labels it (the shape from the 2 x 2 system, not an eigenvector
solve).
Ride metrics: the unweighted ones by their closed forms; body_acc_wk by
the issue's structured solve in Wk's modal basis, made once: per Wk pole
pair the coupling row c (s I - A)^-1 X c^T, the car's system eliminated by
hand and vectorised over the designs, summed with the weights
2 g Wk(s) (float64 throughout: NumPy's linear algebra has no long double).
Designs in chunks of 10^5, uniform in the issue's ranges, drawn by NumPy
(not qcar's generator: the cost is compared; --check FILE takes the
designs of a qcar sweep CSV instead and compares every column with it).
Then, for scale, what SciPy offers for the weighted metric without the
modal sum: solve_continuous_lyapunov of the 12 states (the car, Wk's
sections in cascade), which has no stacked form, in a loop over
N_LYAPUNOV designs, checked against the vectorised value.
--csv FILE writes the columns as qcar sweep's CSV does (numpy.savetxt,
%.17g: NumPy has no shortest round-trip format), so that the whole
process does what qcar sweep does.
  usage: sweep.py [N [N_LYAPUNOV]] [--csv FILE] | sweep.py --check FILE
  (default N = 10^6, N_LYAPUNOV = 0)"""
import sys
import time

import numpy as np

CHUNK = 100000
G = 9.80665
GV = 4 * np.pi**2 * 0.1**2 * 256e-6 * 20.0   # class C at 20 m/s: white road velocity


def wk_basis():
    """Wk's poles (one of each pair, Im > 0) and the weights 2 g Wk(-lambda)."""
    w = lambda f: 2 * np.pi * f
    w1, w2, w3, w4, w5, w6 = w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35)
    sec = [(1, 0, 0, np.sqrt(2) * w1, w1**2), (0, 0, w2**2, np.sqrt(2) * w2, w2**2),
           (0, w4**2 / w3, w4**2, w4 / 0.63, w4**2), (1, w5 / 0.91, w5**2, w6 / 0.91, w6**2)]
    num = lambda k, s: (k[0] * s + k[1]) * s + k[2]
    den = lambda k, s: (s + k[3]) * s + k[4]
    lam = np.array([complex(-k[3] / 2, np.sqrt(k[4] - k[3]**2 / 4)) for k in sec])
    kappa = []
    for j, l in enumerate(lam):
        g = np.prod([num(k, l) / (l - np.conj(l) if i == j else den(k, l))
                     for i, k in enumerate(sec)])
        wk = np.prod([num(k, -l) / den(k, -l) for k in sec])
        kappa.append(2 * g * wk)
    return lam, np.array(kappa)


def modes(m1, m2, k, c, kt):
    """fn and zeta of the body and wheel-hop modes, labelled as qcar does:
    an oscillatory mode is the body's where the body has at least half its
    kinetic energy, m2 |v_body|^2 / (m1 |v_wheel|^2 + m2 |v_body|^2), the
    shape from the body's row; of two with one label, the more so."""
    a = np.zeros((m1.size, 4, 4))
    a[:, 0, 2] = a[:, 1, 3] = 1.0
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
    r = (c[:, None] * lam + k[:, None]) / (m2[:, None] * lam**2 + c[:, None] * lam + k[:, None])
    e = m2[:, None] * np.abs(r)**2
    e = e / (m1[:, None] + e)
    osc = lam.imag > 0
    out = np.full((m1.size, 4), np.nan)
    for col, body in ((0, True), (2, False)):
        score = np.where(osc & ((e >= 0.5) == body), e if body else -e, -np.inf)
        j = np.argmax(score, axis=1)[:, None]
        has = np.isfinite(np.take_along_axis(score, j, axis=1))[:, 0]
        fn = np.take_along_axis(wn, j, axis=1)[:, 0] / (2 * np.pi)
        zeta = np.take_along_axis(-lam.real / wn, j, axis=1)[:, 0]
        out[has, col], out[has, col + 1] = fn[has], zeta[has]
    return out


def ride(m1, m2, k, c, kt, lam, kappa):
    h = GV / 4
    m = m1 + m2
    km = k * m
    dv = c * kt * m2 * m2
    acc2 = h * (k * km + c * c * kt) / (c * m2 * m2)
    travel2 = h * m / c
    ts = m2 * kt - km
    tire2 = h * (kt * c * c * m * m + m1 * ts * ts + m2 * km * km) / (dv * kt)
    # X c^T: (p_t, p_r, p_1, 0), then c (s I - A)^-1 X c^T = -s N(s) / D(s)
    pt = -h * (kt * c * c * m + km * km - k * kt * m1 * m2) / dv
    pr = -h * km / (c * m2)
    p1 = h * kt / m2
    wk2 = np.zeros_like(m1)
    for l, q in zip(lam, kappa):
        s = -l
        n = k * pr * (m1 * s * s + kt) + (k + c * s) * (kt * pt - m1 * p1 * s)
        d = (m1 * s * s + kt) * (m2 * s * s + c * s + k) + (k + c * s) * m2 * s * s
        wk2 += 2 * (q * (-s * n / d)).real
    tire = np.sqrt(tire2)
    return np.stack([np.sqrt(acc2), np.sqrt(wk2), np.sqrt(travel2), kt * tire,
                     kt * tire / (m * G)], axis=1)


def sweep(d):
    lam, kappa = wk_basis()
    out = []
    for i in range(0, len(d), CHUNK):
        m1, m2, k, c, kt = d[i:i + CHUNK].T
        out.append(np.hstack([modes(m1, m2, k, c, kt), ride(m1, m2, k, c, kt, lam, kappa)]))
    return np.vstack(out)


def wk_by_scipy(m1, m2, k, c, kt):
    """body_acc_wk by scipy.linalg.solve_continuous_lyapunov, one design: the
    car, then Wk's four sections in cascade, each in controllable form (the
    whole filter in one companion form is too ill-conditioned: its entries
    reach 7e12)."""
    import scipy.linalg
    w = lambda f: 2 * np.pi * f
    w1, w2, w3, w4, w5, w6 = w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35)
    sec = [(1, 0, 0, np.sqrt(2) * w1, w1**2), (0, 0, w2**2, np.sqrt(2) * w2, w2**2),
           (0, w4**2 / w3, w4**2, w4 / 0.63, w4**2), (1, w5 / 0.91, w5**2, w6 / 0.91, w6**2)]
    a = np.zeros((12, 12))
    a[0, 2], a[1, 3], a[1, 2] = 1, 1, -1
    a[2, :4] = [-kt / m1, k / m1, -c / m1, c / m1]
    a[3, :4] = [0, -k / m2, c / m2, -c / m2]
    row = np.zeros(12)   # the section's input as a row over the states
    row[:4] = a[3, :4]
    for i, (n2, n1, n0, a1, a0) in enumerate(sec):
        p = 4 + 2 * i
        a[p, p + 1] = 1
        a[p + 1, p], a[p + 1, p + 1] = -a0, -a1
        a[p + 1] += row
        out = n2 * row
        out[p] += n0 - n2 * a0
        out[p + 1] += n1 - n2 * a1
        row = out
    b = np.zeros((12, 1))
    b[0] = -1
    p = scipy.linalg.solve_continuous_lyapunov(a, -(GV / 2) * (b @ b.T))
    return np.sqrt(row @ p @ row)


def check(path):
    """Every column against a qcar sweep CSV of the same designs (C > 0)."""
    with open(path) as f:
        head = f.readline().strip().split(",")
        rows = [l.strip().split(",") for l in f if l[0].isdigit()]
    num = lambda x: float(x) if x else np.nan
    t = np.array([[num(x) for x in r] for r in rows])
    col = {n: i for i, n in enumerate(head)}
    t = t[t[:, col["c"]] > 0]
    got = sweep(t[:, [col[n] for n in ("m1", "m2", "k", "c", "kt")]])
    names = ["body_fn_hz", "body_zeta", "wheel_fn_hz", "wheel_zeta", "body_acc",
             "body_acc_wk", "travel", "tire_load", "tire_load_ratio"]
    worst = 0.0
    for j, n in enumerate(names):
        want = t[:, col[n]]
        both = ~np.isnan(want) & ~np.isnan(got[:, j])
        apart = np.sum(np.isnan(want) != np.isnan(got[:, j]))
        rel = np.abs(got[both, j] / want[both] - 1)
        print("  %-16s %d designs, largest relative difference %.2g; empty in one only: %d"
              % (n, both.sum(), rel.max(), apart))
        worst = max(worst, rel.max() if apart == 0 else np.inf)
    print("check against %s: %d designs, every column within %.2g" % (path, len(t), worst))
    return worst < 1e-9


def main():
    if len(sys.argv) > 2 and sys.argv[1] == "--check":
        sys.exit(0 if check(sys.argv[2]) else 1)
    args = sys.argv[1:]
    csv = None
    if "--csv" in args:
        i = args.index("--csv")
        csv = args[i + 1]
        del args[i:i + 2]
    n = int(args[0]) if len(args) > 0 else 1000000
    n_lyap = int(args[1]) if len(args) > 1 else 0
    rng = np.random.default_rng(1)
    d = np.stack([rng.uniform(20, 200, n), rng.uniform(100, 2000, n),
                  rng.uniform(5e3, 2e5, n), rng.uniform(0, 2e4, n),
                  rng.uniform(5e4, 1e6, n)], axis=1)
    t0 = time.perf_counter()
    r = sweep(d)
    t1 = time.perf_counter()
    print("NumPy, %d designs, modes and the six ride metrics (Wk included): %.0f ms, "
          "%.0f designs/s (%d with a body mode)"
          % (n, 1e3 * (t1 - t0), n / (t1 - t0), np.sum(~np.isnan(r[:, 0]))))
    if csv:
        t0 = time.perf_counter()
        head = ("index,m1,m2,k,c,kt,body_fn_hz,body_zeta,wheel_fn_hz,wheel_zeta,body_acc,"
                "body_acc_wk,travel,tire_load,tire_load_ratio,feasible")
        np.savetxt(csv, np.hstack([np.arange(n)[:, None], d, r, np.ones((n, 1))]), fmt="%.17g",
                   delimiter=",", header=head, comments="")
        print("numpy.savetxt of the %d rows: %.0f ms" % (n, 1e3 * (time.perf_counter() - t0)))
    if n_lyap:
        t0 = time.perf_counter()
        wk = [wk_by_scipy(*d[i]) for i in range(n_lyap)]
        t1 = time.perf_counter()
        off = np.max(np.abs(np.array(wk) / r[:n_lyap, 5] - 1))
        print("SciPy solve_continuous_lyapunov, car and Wk (12 states), %d designs in a loop: "
              "%.1f us per design (body_acc_wk within %.1g of the vectorised value)"
              % (n_lyap, 1e6 * (t1 - t0) / n_lyap, off))


if __name__ == "__main__":
    main()
