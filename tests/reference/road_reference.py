#!/usr/bin/env python3
"""Writes tests/reference/road_reference.h: the six RMS ride metrics of a
set of vehicles on the ISO 8608 class C road at 20 m/s (w = 2, no band),
from the stationary covariance of the car with ISO 2631-1 Wk appended,

    A P + P A^T + B W B^T = 0,   W = Gv / 2,  Gv = 4 pi^2 n0^2 Gd(n0) v,

solved with mpmath at 60 significant digits.  Nothing is taken from qcar's
code: the car is written from its equations of motion in the states
(z1 - q, z2 - z1, z1', z2'), Wk in the controllable canonical form of the
product of its four ISO sections (multiplied out here), and the equation
as its N (N + 1) / 2 equations i <= j in the unknowns P_ij, i <= j, by
mpmath's LU.  The parameters are the doubles of the table, converted
exactly; n0 = 0.1 and Gd(n0) = 256e-6 likewise.
Run: python3 tests/reference/road_reference.py > tests/reference/road_reference.h
"""
import mpmath as mp

mp.mp.dps = 60

# name, m1, m2, K, C, Kt
VEHICLES = [
    ("table1", 45.4, 317.5, 22000.0, 1520.0, 192000.0),
    # design 2847 of the sweep of issue 23: a damper that locks a 1.8 kg
    # body to a 795 kg wheel, the locked mode at zeta 1.3e-9
    ("sweep_2847", 794.8654796849601, 1.8238831065035366, 75.0089315630016,
     1517800.8084628652, 719.0840534282738),
    ("heavy_wheel_locked", 15216.176023794003, 1.7657783481730578, 3222269.144072071,
     579219.2830540662, 2908.5097784494806),
    ("light_wheel_mode", 1000.0, 1.0, 1e6, 1.0, 1000.0),
    ("c_tiny", 45.4, 317.5, 22000.0, 1e-6, 192000.0),
    ("stiff_tire", 40.0, 300.0, 20000.0, 1500.0, 1e9),
    ("damper_5e4", 45.4, 317.5, 22000.0, 5e4, 192000.0),
    ("ratio_1e5", 0.2, 20000.0, 50.0, 1e-7, 1e8),
    ("ratio_1e-5", 20000.0, 0.2, 2e7, 2e6, 500.0),
    ("truck", 700.0, 4500.0, 1e6, 2e4, 3.5e6),
]

# The designs of the sweep's golden cases, the six of 10^6 random designs
# over the ranges of issue 14 where the route through the real Schur form
# of Wk was furthest off (17 to 32 eps in body_acc_wk), and twelve drawn
# uniformly over those ranges (Python's random.Random(20261225), rounded).
SWEEP_VEHICLES = [
    ("golden_k15000_c800", 45.4, 317.5, 15000.0, 800.0, 192000.0),
    ("golden_k27500_c800", 45.4, 317.5, 27500.0, 800.0, 192000.0),
    ("golden_k27500_c1600", 45.4, 317.5, 27500.0, 1600.0, 192000.0),
    ("golden_k40000_c800", 45.4, 317.5, 40000.0, 800.0, 192000.0),
    ("golden_k40000_c1600", 45.4, 317.5, 40000.0, 1600.0, 192000.0),
    ("golden_random_3", 45.4, 317.5, 15344.171152494133, 703.3162471666509, 192000.0),
    ("golden_random_4", 45.4, 317.5, 11446.523759858397, 1002.8829877505746, 192000.0),
    ("worst_1", 26.16081497696704, 1862.4545153938338, 6590.210856701875, 83.83476963261138,
     232951.16753378982),
    ("worst_2", 32.96711772725608, 1957.640358185402, 11110.498924202682, 65.30916880045146,
     171580.59625484873),
    ("worst_3", 27.243774944870843, 1954.4701160251398, 14977.277486497771, 236.80279008293058,
     641614.000419896),
    ("worst_4", 20.122036039681518, 1973.671580541128, 23434.642493852883, 468.7062902311756,
     472786.74741893786),
    ("worst_5", 25.190359899595613, 1379.2575755882608, 9034.899461160818, 37.947601623455895,
     589874.0969363492),
    ("worst_6", 29.787662046068114, 1807.8661457713986, 7922.480018329499, 177.52416278158822,
     108077.7820541774),
    ("uniform_00", 180.448294, 1870.913, 199184.823, 14994.591, 295804.23),
    ("uniform_01", 50.700895, 421.272303, 20470.363, 11732.626, 647353.125),
    ("uniform_02", 95.841632, 1601.067, 186687.561, 4883.953, 772689.207),
    ("uniform_03", 193.209883, 473.149777, 44435.848, 7934.755, 992229.788),
    ("uniform_04", 98.827141, 964.023612, 191261.616, 297.99652, 225136.815),
    ("uniform_05", 101.422637, 1891.866, 190749.665, 18255.522, 987347.896),
    ("uniform_06", 176.375406, 1868.794, 111075.476, 5947.764, 852692.065),
    ("uniform_07", 106.220403, 1945.101, 143653.864, 11462.146, 983511.079),
    ("uniform_08", 114.798139, 321.098956, 199837.514, 14256.312, 173515.761),
    ("uniform_09", 164.986541, 1694.641, 63043.656, 15301.129, 299609.323),
    ("uniform_10", 47.393126, 219.807855, 183595.988, 11882.333, 527751.995),
    ("uniform_11", 182.219771, 619.011458, 113932.955, 15008.864, 881596.913),
]

G = mp.mpf(9.80665)


def wk_polynomials():
    """Numerator and denominator of Wk(s), highest power first."""
    w = lambda f: 2 * mp.pi * mp.mpf(f)
    w1, w2, w3, w4, w5, w6 = w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35)
    q1, q4, q5, q6 = 1 / mp.sqrt(2), mp.mpf(0.63), mp.mpf(0.91), mp.mpf(0.91)
    sections = [
        ([1, 0, 0], [1, w1 / q1, w1 ** 2]),                 # high-pass
        ([0, 0, w2 ** 2], [1, w2 / q1, w2 ** 2]),           # low-pass
        ([0, w4 ** 2 / w3, w4 ** 2], [1, w4 / q4, w4 ** 2]),  # transition
        ([1, w5 / q5, w5 ** 2], [1, w6 / q6, w6 ** 2]),     # upward step
    ]

    def mul(a, b):
        r = [mp.mpf(0)] * (len(a) + len(b) - 1)
        for i, x in enumerate(a):
            for j, y in enumerate(b):
                r[i + j] += mp.mpf(x) * mp.mpf(y)
        return r

    num, den = [mp.mpf(1)], [mp.mpf(1)]
    for n, d in sections:
        num, den = mul(num, n), mul(den, d)
    return num, den


def metrics(m1, m2, k, c, kt):
    m1, m2, k, c, kt = (mp.mpf(x) for x in (m1, m2, k, c, kt))
    gv = 4 * mp.pi ** 2 * mp.mpf(0.1) ** 2 * mp.mpf(256e-6) * mp.mpf(20.0)
    num, den = wk_polynomials()
    assert den[0] == 1 and num[0] == 0   # monic, strictly proper
    nf, nc = 8, 4
    n = nc + nf
    a = mp.zeros(n, n)
    b = [mp.mpf(0)] * n
    a[0, 2] = 1                       # (z1 - q)' = z1' - q'
    a[1, 3], a[1, 2] = 1, -1          # (z2 - z1)' = z2' - z1'
    a[2, 0], a[2, 1], a[2, 2], a[2, 3] = -kt / m1, k / m1, -c / m1, c / m1
    a[3, 1], a[3, 2], a[3, 3] = -k / m2, c / m2, -c / m2
    b[0] = -1
    acc = [a[3, j] for j in range(nc)]
    # Wk fed by z2'': x' = F x + e_last z2'', y = cw x
    for i in range(nf - 1):
        a[nc + i, nc + i + 1] = 1
    for j in range(nf):
        a[nc + nf - 1, nc + j] = -den[nf - j]
    for j in range(nc):
        a[nc + nf - 1, j] = acc[j]
    cw = [num[nf - j] for j in range(nf)]
    idx = {}
    for i in range(n):
        for j in range(i, n):
            idx[(i, j)] = len(idx)
    key = lambda i, j: idx[(min(i, j), max(i, j))]
    lop = mp.zeros(len(idx), len(idx))
    rhs = mp.zeros(len(idx), 1)
    for (i, j), e in idx.items():
        for q in range(n):
            if a[i, q] != 0:
                lop[e, key(q, j)] += a[i, q]
            if a[j, q] != 0:
                lop[e, key(i, q)] += a[j, q]
        rhs[e] = -gv / 2 * b[i] * b[j]
    x = mp.lu_solve(lop, rhs)
    p = lambda i, j: x[key(i, j)]
    acc2 = sum(acc[i] * acc[j] * p(i, j) for i in range(nc) for j in range(nc))
    wk2 = sum(cw[i] * cw[j] * p(nc + i, nc + j) for i in range(nf) for j in range(nf))
    tire = mp.sqrt(p(0, 0))
    return [mp.sqrt(acc2), mp.sqrt(wk2), mp.sqrt(p(1, 1)), tire, kt * tire,
            kt * tire / ((m1 + m2) * G)]


def main():
    print("/* road_reference.h - written by tests/reference/road_reference.py")
    print(" * (mpmath, 60 digits, the Lyapunov equation of the car with Wk in")
    print(" * controllable canonical form); do not edit.  The six RMS metrics in")
    print(" * the order of qcar_road_metric, class C at 20 m/s. */")
    print("#define ROAD_REF_COUNT %d" % len(VEHICLES))
    print("static const struct road_ref {")
    print("\tconst char *name;")
    print("\tdouble m1, m2, k, c, kt;")
    print("\tdouble rms[6];")
    print("} road_ref[ROAD_REF_COUNT] = {")
    rows(VEHICLES)
    print("};")
    print("/* Designs of the sweep's ranges (SWEEP_VEHICLES of the script). */")
    print("#define ROAD_REF_SWEEP_COUNT %d" % len(SWEEP_VEHICLES))
    print("static const struct road_ref road_ref_sweep[ROAD_REF_SWEEP_COUNT] = {")
    rows(SWEEP_VEHICLES)
    print("};")


def rows(vehicles):
    for name, *v in vehicles:
        r = metrics(*v)
        print("\t{ \"%s\", %s,\n\t  { %s } }," % (name, ", ".join(repr(float(x)) for x in v),
                                              ", ".join(mp.nstr(y, 20) for y in r)))


if __name__ == "__main__":
    main()
