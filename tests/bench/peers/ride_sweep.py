"""ride_sweep.py - designs of the half car (qcar's built-in `half`, one
side of the full car) on the ISO 8608 road of class C at 20 m/s, the rear
wheel meeting the road (a + b) / v after the front one, every road row of
`qcar sweep --model half`: each output's RMS, the weighted RMS of the
three accelerations (ISO 2631-1 Wk, We), and the seat's vibration total
value, with the modes.  The model and the weightings are built here from
their parameters and the standard's formulas (doc/theory-models.md,
doc/theory-road.md), independently of qcar, by two routes:

  lyapunov    per design in a loop: the state with each weighting's filter
              appended, scipy.linalg.solve_continuous_lyapunov for the
              front, rear and cross terms and scipy.linalg.expm for the
              delay, P = X_ff + X_rr + e^(A d) X_fr + (e^(A d) X_fr)^T;
  quadrature  vectorised over every design at once: |H|^2 G on a log grid
              of frequencies (a batched 4 x 4 complex solve per design and
              frequency), the trapezoidal rule.

  ride_sweep.py [N]              times both routes on N random designs (CPU time)
                                 (default 2000; kf, kr, cf, cr spread
                                 +-30 % about the built-in values)
  ride_sweep.py --check FILE     recomputes every row of a `qcar sweep
                                 --model half --format csv` file from the
                                 parameters in it and prints the largest
                                 relative difference per column
"""
import sys
import time

t_start = time.perf_counter()
import numpy as np
import scipy.linalg
import scipy.signal
t_import = time.perf_counter() - t_start

G0 = 9.80665
N0 = 0.1
GD0 = 256e-6         # class C (16e-6 4^2), m^3
SPEED = 20.0

BASE = dict(m=16975 / 9.81 / 2, iy=3267 / 2, a=1.189, b=1.696, mf=35.0, mr=30.0,
            kf=17000.0, kr=19000.0, cf=1000.0, cr=1200.0, ktf=180000.0, ktr=180000.0,
            xs=0.5)
ROWS = ["heave_acc", "heave_acc_wk", "pitch_acc", "pitch_acc_we", "seat_acc", "seat_acc_wk",
        "travel_front", "travel_rear", "tire_load_front", "tire_load_rear",
        "tire_load_ratio_front", "tire_load_ratio_rear", "seat"]
LABELS = ["heave", "pitch", "front-wheel-hop", "rear-wheel-hop"]


def weighting(f1, f2, f3, f4, q4, f5, q5, f6, q6):
    """ISO 2631-1 Annex A: Hh Hl Ht Hs as one transfer function."""
    w = [2 * np.pi * f if np.isfinite(f) else np.inf for f in (f1, f2, f3, f4, f5, f6)]
    w1, w2, w3, w4, w5, w6 = w
    q1 = 1 / np.sqrt(2)
    num = np.polymul([1, 0, 0], [w2 * w2])
    den = np.polymul([1, w1 / q1, w1 * w1], [1, w2 / q1, w2 * w2])
    # Ht = (1 + s/w3) / (1 + s/(q4 w4) + s^2/w4^2)
    num = np.polymul(num, [1 / w3, 1] if np.isfinite(w3) else [1])
    den = np.polymul(den, [1 / (w4 * w4), 1 / (q4 * w4), 1])
    if np.isfinite(w5):
        # Hs = (s^2 + w5 s/q5 + w5^2) / (s^2 + w6 s/q6 + w6^2) * (w6/w5)^2 ... as written
        # in the standard: gain (w6/w5)^2 at high frequency is 1 with this form
        num = np.polymul(num, [1, w5 / q5, w5 * w5])
        den = np.polymul(den, [1, w6 / q6, w6 * w6])
    return num, den


WK_CONSTANTS = (0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91)
WE_CONSTANTS = (0.4, 100, 1, 1, 0.63, np.inf, 1, np.inf, 1)
WK = weighting(*WK_CONSTANTS)
WE = weighting(*WE_CONSTANTS)


def cascade(f1, f2, f3, f4, q4, f5, q5, f6, q6):
    """The same weighting as a state space: its sections in series, each
    realised on its own (the product's companion form loses digits: its
    coefficients span twenty decades)."""
    w1, w2, w4 = (2 * np.pi * f for f in (f1, f2, f4))
    q1 = 1 / np.sqrt(2)
    secs = [([1, 0, 0], [1, w1 / q1, w1 * w1]), ([w2 * w2], [1, w2 / q1, w2 * w2])]
    if np.isfinite(f3):
        w3 = 2 * np.pi * f3
        secs.append(([w4 * w4 / w3, w4 * w4], [1, w4 / q4, w4 * w4]))
    else:
        secs.append(([w4 * w4], [1, w4 / q4, w4 * w4]))
    if np.isfinite(f5):
        w5, w6 = 2 * np.pi * f5, 2 * np.pi * f6
        secs.append(([1, w5 / q5, w5 * w5], [1, w6 / q6, w6 * w6]))
    A, B, C, D = np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))
    for num, den in secs:
        a, b, c, d = scipy.signal.tf2ss(num, den)
        n0 = A.shape[0]
        A = np.block([[A, np.zeros((n0, a.shape[0]))], [b @ C, a]])
        B = np.vstack([B, b @ D])
        C, D = np.hstack([d @ C, c]), d @ D
    return A, B, C, D


WK_SS = cascade(*WK_CONSTANTS)
WE_SS = cascade(*WE_CONSTANTS)


def model(p):
    """M, C, K, Kr (DOFs z, theta, zf, zr; a body point at x moves z - x theta)
    and the output rows in x = [q; q'] with the direct term on r."""
    m, iy, a, b = p["m"], p["iy"], p["a"], p["b"]
    M = np.diag([m, iy, p["mf"], p["mr"]])
    gsf = np.array([1, -a, -1, 0.0])
    gsr = np.array([1, b, 0, -1.0])
    gtf = np.array([0, 0, 1, 0.0])
    gtr = np.array([0, 0, 0, 1.0])
    K = p["kf"] * np.outer(gsf, gsf) + p["kr"] * np.outer(gsr, gsr) + \
        p["ktf"] * np.outer(gtf, gtf) + p["ktr"] * np.outer(gtr, gtr)
    C = p["cf"] * np.outer(gsf, gsf) + p["cr"] * np.outer(gsr, gsr)
    Kr = np.zeros((4, 2))
    Kr[2, 0] = p["ktf"]
    Kr[3, 1] = p["ktr"]
    Mi = np.diag(1 / np.diag(M))
    A = np.block([[np.zeros((4, 4)), np.eye(4)], [-Mi @ K, -Mi @ C]])
    B = np.vstack([np.zeros((4, 2)), Mi @ Kr])
    acc = np.hstack([-Mi @ K, -Mi @ C])
    accd = Mi @ Kr
    seat = np.array([1, -p["xs"], 0, 0.0])
    qs = np.linalg.solve(K, -G0 * np.array([m, 0, p["mf"], p["mr"]]))
    sf, sr = p["ktf"] * gtf @ qs, p["ktr"] * gtr @ qs
    z4 = np.zeros(4)
    out = {  # name: (row on x, row on r, weighting)
        "heave_acc": (acc[0], accd[0], WK),
        "pitch_acc": (acc[1], accd[1], WE),
        "seat_acc": (seat @ acc, seat @ accd, WK),
        "travel_front": (np.concatenate([gsf, z4]), np.zeros(2), None),
        "travel_rear": (np.concatenate([gsr, z4]), np.zeros(2), None),
        "tire_load_front": (p["ktf"] * np.concatenate([gtf, z4]), np.array([-p["ktf"], 0]), None),
        "tire_load_rear": (p["ktr"] * np.concatenate([gtr, z4]), np.array([0, -p["ktr"]]), None),
        "tire_load_ratio_front": (p["ktf"] * np.concatenate([gtf, z4]) / sf,
                                  np.array([-p["ktf"] / sf, 0]), None),
        "tire_load_ratio_rear": (p["ktr"] * np.concatenate([gtr, z4]) / sr,
                                 np.array([0, -p["ktr"] / sr]), None),
    }
    return M, C, K, A, B, out


def modes(M, A):
    """fn, zeta per label: the oscillatory poles in order of frequency, each
    labelled by the DOF of the largest share of m_ii |v_i|^2."""
    lam, V = np.linalg.eig(A)
    res = {}
    osc = [(abs(l), l, V[:4, j]) for j, l in enumerate(lam) if l.imag > 0]
    for wn, l, v in sorted(osc, key=lambda t: t[0]):
        label = LABELS[int(np.argmax(np.diag(M) * np.abs(v) ** 2))]
        res.setdefault(label, (wn / (2 * np.pi), -l.real / wn))
    return res


def lyapunov_rows(p):
    """Every row by the Lyapunov equation with the rear input delayed."""
    M, C, K, A, B, out = model(p)
    W = 0.5 * 4 * np.pi ** 2 * N0 ** 2 * GD0 * SPEED   # two-sided, road velocity
    d = (p["a"] + p["b"]) / SPEED
    # xi = x + A^-1 B r is driven by r': the input matrix A^-1 B; y = c xi + (D - c A^-1 B) r,
    # the static part zero for every row of the half car (two supports).
    G = np.linalg.solve(A, B)
    rms = {}

    def cov(Aa, Ga):
        gf, gr = Ga[:, [0]], Ga[:, [1]]
        xff = scipy.linalg.solve_continuous_lyapunov(Aa, -gf @ gf.T)
        xrr = scipy.linalg.solve_continuous_lyapunov(Aa, -gr @ gr.T)
        xfr = scipy.linalg.solve_continuous_lyapunov(Aa, -gf @ gr.T)
        cross = scipy.linalg.expm(Aa * d) @ xfr
        return W * (xff + xrr + cross + cross.T)

    P = cov(A, G)
    for name, (c, dr, wt) in out.items():
        static = dr - c @ G
        assert np.max(np.abs(static)) < 1e-9 * max(1.0, np.max(np.abs(c @ G))), name
        rms[name] = np.sqrt(c @ P @ c)
        if wt is None:
            continue
        aw, bw, cw, dw = WK_SS if wt is WK else WE_SS
        n, nw = A.shape[0], aw.shape[0]
        Aa = np.block([[A, np.zeros((n, nw))], [bw @ c[None, :], aw]])
        Ga = np.vstack([G, np.zeros((nw, 2))])
        ca = np.concatenate([dw[0, 0] * c, cw[0]])
        Pa = cov(Aa, Ga)
        rms[name + ("_wk" if wt is WK else "_we")] = np.sqrt(ca @ Pa @ ca)
    rms["seat"] = np.sqrt(rms["seat_acc_wk"] ** 2 + (0.4 * rms["pitch_acc_we"]) ** 2)
    return rms, modes(M, A)


def quadrature_rows(designs, nf=4000):
    """Every row of every design at once: |H(j 2 pi f)|^2 G(f) on a log grid
    1e-3 .. 1e5 Hz, the trapezoidal rule in ln f."""
    f = np.logspace(-3, 5, nf)
    w = 2 * np.pi * f
    s = 1j * w
    gf = GD0 * N0 ** 2 * SPEED / f ** 2   # one-sided temporal PSD of the road, w = 2
    res = {name: np.empty(len(designs)) for name in ROWS}
    P = {k: np.array([d[k] for d in designs]) for k in BASE}
    D = len(designs)
    Mm = np.zeros((D, 4, 4))
    Kk = np.zeros((D, 4, 4))
    Cc = np.zeros((D, 4, 4))
    for i, d in enumerate(designs):
        Mi, Ci, Ki, _, _, _ = model(d)
        Mm[i], Cc[i], Kk[i] = Mi, Ci, Ki
    Kr = np.zeros((D, 4, 2))
    Kr[:, 2, 0], Kr[:, 3, 1] = P["ktf"], P["ktr"]
    dyn = -w[None, :, None, None] ** 2 * Mm[:, None] + s[None, :, None, None] * Cc[:, None] + \
        Kk[:, None]
    Q = np.linalg.solve(dyn, np.broadcast_to(Kr[:, None], (D, nf, 4, 2)).astype(complex))
    tau = (P["a"] + P["b"]) / SPEED
    e = np.stack([np.ones((D, nf)), np.exp(-s[None, :] * tau[:, None])], axis=-1)
    q = np.einsum("dfic,dfc->dfi", Q, e)           # DOF responses to the road at the front
    acc = s[None, :, None] ** 2 * q
    wk = np.polyval(WK[0], s) / np.polyval(WK[1], s)
    we = np.polyval(WE[0], s) / np.polyval(WE[1], s)
    qs = np.stack([np.linalg.solve(Kk[i], -G0 * np.array([P["m"][i], 0, P["mf"][i], P["mr"][i]]))
                   for i in range(D)])
    sf, sr = P["ktf"] * qs[:, 2], P["ktr"] * qs[:, 3]
    H = {
        "heave_acc": acc[:, :, 0], "pitch_acc": acc[:, :, 1],
        "seat_acc": acc[:, :, 0] - P["xs"][:, None] * acc[:, :, 1],
        "travel_front": q[:, :, 0] - P["a"][:, None] * q[:, :, 1] - q[:, :, 2],
        "travel_rear": q[:, :, 0] + P["b"][:, None] * q[:, :, 1] - q[:, :, 3],
        "tire_load_front": P["ktf"][:, None] * (q[:, :, 2] - 1),
        "tire_load_rear": P["ktr"][:, None] * (q[:, :, 3] - e[:, :, 1]),
    }
    H["tire_load_ratio_front"] = H["tire_load_front"] / sf[:, None]
    H["tire_load_ratio_rear"] = H["tire_load_rear"] / sr[:, None]
    H["heave_acc_wk"] = H["heave_acc"] * wk
    H["pitch_acc_we"] = H["pitch_acc"] * we
    H["seat_acc_wk"] = H["seat_acc"] * wk
    lnf = np.log(f)
    for name, h in H.items():
        res[name] = np.sqrt(np.trapz(np.abs(h) ** 2 * gf * f, lnf, axis=1))
    res["seat"] = np.sqrt(res["seat_acc_wk"] ** 2 + (0.4 * res["pitch_acc_we"]) ** 2)
    return res


def check(path):
    import csv
    with open(path) as fh:
        rdr = csv.reader(fh)
        head = next(rdr)
        rows = [r for r in rdr if r and not r[0].startswith("#")]
    worst = {}
    designs = []
    for r in rows:
        d = {k: float(r[head.index(k)]) for k in BASE}
        designs.append(d)
        rms, md = lyapunov_rows(d)
        for name in ROWS:
            got = float(r[head.index(name)])
            worst[name] = max(worst.get(name, 0.0), abs(got - rms[name]) / rms[name])
        for label in LABELS:
            fn, zeta = md[label]
            for col, ref in ((label + "_fn_hz", fn), (label + "_zeta", zeta)):
                got = float(r[head.index(col)])
                worst[col] = max(worst.get(col, 0.0), abs(got - ref) / ref)
    quad = quadrature_rows(designs)
    worst_q = 0.0
    for i, r in enumerate(rows):
        for name in ROWS:
            worst_q = max(worst_q, abs(float(r[head.index(name)]) - quad[name][i]) / quad[name][i])
    print("%d designs of %s against SciPy's Lyapunov route (largest relative difference):"
          % (len(rows), path))
    for name, v in worst.items():
        print("  %-24s %.3g" % (name, v))
    print("  every row against the vectorised quadrature: %.3g" % worst_q)


def timing(n):
    rng = np.random.default_rng(1)
    designs = []
    for _ in range(n):
        d = dict(BASE)
        for k in ("kf", "kr", "cf", "cr"):
            d[k] = BASE[k] * rng.uniform(0.7, 1.3)
        designs.append(d)
    # CPU time, as bench_ride_sweep measures qcar's: a loaded machine
    # inflates it less than the wall clock
    t0 = time.process_time()
    for d in designs:
        lyapunov_rows(d)
    t_lyap = (time.process_time() - t0) / n
    t0 = time.process_time()
    quadrature_rows(designs, nf=2000)
    t_quad = (time.process_time() - t0) / n
    print("half car with delay, every road row and the modes, %d designs, CPU time "
          "(imports %.0f ms):" % (n, 1e3 * t_import))
    print("  %-62s %9.1f us/design" % ("solve_continuous_lyapunov + expm per design, loop",
                                       1e6 * t_lyap))
    print("  %-62s %9.1f us/design" % ("quadrature vectorised over designs (2000 frequencies)",
                                       1e6 * t_quad))


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--check":
        check(sys.argv[2])
    else:
        timing(int(sys.argv[1]) if len(sys.argv) > 1 else 2000)
