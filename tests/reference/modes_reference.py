#!/usr/bin/env python3
"""Writes tests/reference/modes_reference.h: natural frequency and damping
ratio of every oscillatory mode of a set of vehicles, from the roots of the
characteristic polynomial
    m1 m2 s^4 + C (m1 + m2) s^3 + (m1 K + m2 K + m2 Kt) s^2 + C Kt s + K Kt
computed with mpmath at 60 significant digits from the parameters as doubles
(each double converted exactly).  Run: python3 tests/reference/modes_reference.py
"""
import mpmath as mp

mp.mp.dps = 60

# name, m1, m2, K, C, Kt
VEHICLES = [
    ("table1", 45.4, 317.5, 22000.0, 1520.0, 192000.0),
    ("light_wheel_mode", 1000.0, 1.0, 1e6, 1.0, 1000.0),
    ("c_tiny", 45.4, 317.5, 22000.0, 1e-6, 192000.0),
    ("c_1e-3", 45.4, 317.5, 22000.0, 1e-3, 192000.0),
    ("stiff_tire", 40.0, 300.0, 20000.0, 1500.0, 1e9),
    ("stiff_tire_light_c", 40.0, 300.0, 20000.0, 0.01, 1e9),
    ("heavy_wheel", 500.0, 50.0, 20000.0, 1000.0, 200000.0),
    ("damper_5e4", 45.4, 317.5, 22000.0, 5e4, 192000.0),
    ("truck", 700.0, 4500.0, 1e6, 2e4, 3.5e6),
    ("motorbike", 20.0, 120.0, 15000.0, 900.0, 150000.0),
    ("light_both", 10.0, 1e4, 1e5, 0.1, 1e8),
]


def modes(m1, m2, k, c, kt):
    m1, m2, k, c, kt = (mp.mpf(x) for x in (m1, m2, k, c, kt))
    coef = [m1 * m2, c * (m1 + m2), m1 * k + m2 * k + m2 * kt, c * kt, k * kt]
    roots = mp.polyroots(coef, maxsteps=500, extraprec=400)
    out = []
    for r in roots:
        if mp.im(r) > 0:
            wn = abs(r)
            out.append((wn / (2 * mp.pi), -mp.re(r) / wn))
    out.sort()
    return out


def main():
    lines = [
        "/* modes_reference.h - written by tests/reference/modes_reference.py",
        " * (mpmath, 60 digits, roots of the characteristic polynomial); do not",
        " * edit.  fn in Hz and zeta of each oscillatory mode, ascending fn. */",
        "#define MODES_REF_COUNT %d" % len(VEHICLES),
        "static const struct modes_ref {",
        "\tconst char *name;",
        "\tdouble m1, m2, k, c, kt;",
        "\tint n;",
        "\tdouble fn_hz[2], zeta[2];",
        "} modes_ref[MODES_REF_COUNT] = {",
    ]
    for name, m1, m2, k, c, kt in VEHICLES:
        ms = modes(m1, m2, k, c, kt)
        fn = [mp.nstr(f, 20, min_fixed=-1, max_fixed=-1) for f, _ in ms] + ["0"] * (2 - len(ms))
        ze = [mp.nstr(z, 20, min_fixed=-1, max_fixed=-1) for _, z in ms] + ["0"] * (2 - len(ms))
        lines.append('\t{ "%s", %r, %r, %r, %r, %r, %d, { %s, %s }, { %s, %s } },'
                     % (name, m1, m2, k, c, kt, len(ms), fn[0], fn[1], ze[0], ze[1]))
    lines.append("};")
    with open("tests/reference/modes_reference.h", "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
