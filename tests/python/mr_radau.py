"""The MR damper's loops against an independent integrator.

Reads the loops `susplab docs mr-loops` prints (CSV on stdin or in the
file given), integrates the same modified Bouc-Wen equations (Spencer et
al. 1997; stages::corner::mr) with scipy's implicit Radau IIA method at
tight tolerances along the same sine (2.5 Hz, 15 mm, from rest with the
coil settled), and compares the force at every printed sample. Prints the
worst deviation per voltage and "N passed, M failed"; a deviation above
0.05 % of the loop's peak force fails (the
integrator at its 0.1 ms step is within about 0.003 % here).
"""

import csv
import io
import math
import sys

from scipy.integrate import solve_ivp

# Spencer et al. (1997), Table 1, in SI (as MrParameters::SPENCER_1997).
P = dict(c0a=2100.0, c0b=350.0, k0=4690.0, c1a=28300.0, c1b=295.0, k1=500.0, x0=0.143,
         aa=14000.0, ab=69500.0, gamma=3.63e6, beta=3.63e6, A=301.0, n=2.0, eta=190.0)
AMP, F = 0.015, 2.5
W = 2 * math.pi * F
TOL = 0.0005


def path(t):
    return AMP * math.sin(W * t), AMP * W * math.cos(W * t)


def rates(t, s, volt):
    y, z, u = s
    x, v = path(t)
    alpha = P["aa"] + P["ab"] * u
    c0 = P["c0a"] + P["c0b"] * u
    c1 = P["c1a"] + P["c1b"] * u
    yd = (alpha * z + c0 * v + P["k0"] * (x - y)) / (c0 + c1)
    q = v - yd
    zd = (-P["gamma"] * abs(q) * z * abs(z) ** (P["n"] - 1)
          - P["beta"] * q * abs(z) ** P["n"] + P["A"] * q)
    return [yd, zd, -P["eta"] * (u - volt)]


def force(t, s):
    x, _ = path(t)
    c1 = P["c1a"] + P["c1b"] * s[2]
    return c1 * rates(t, s, s[2])[0] + P["k1"] * (x - P["x0"])


def main():
    text = open(sys.argv[1]).read() if len(sys.argv) > 1 else sys.stdin.read()
    rows = list(csv.DictReader(io.StringIO(text)))
    by = {}
    for r in rows:
        by.setdefault(float(r["voltage_v"]), []).append((float(r["t_s"]), float(r["force_n"])))
    passed = failed = 0
    for volt, pts in sorted(by.items()):
        ts = [t for t, _ in pts]
        sol = solve_ivp(rates, (0.0, ts[-1]), [0.0, 0.0, volt], method="Radau", args=(volt,),
                        t_eval=ts, rtol=1e-10, atol=[1e-13, 1e-13, 1e-12], max_step=2e-4)
        if not sol.success:
            print(f"{volt} V: Radau failed: {sol.message}")
            failed += 1
            continue
        ref = [force(t, sol.y[:, k]) for k, t in enumerate(sol.t)]
        peak = max(abs(f) for f in ref)
        worst = max(abs(f - g) for (_, f), g in zip(pts, ref))
        ok = worst <= TOL * peak
        print(f"{volt} V: worst |F - F_Radau| {worst:.3f} N of peak {peak:.0f} N "
              f"({100 * worst / peak:.4f} %) {'ok' if ok else 'FAIL'}")
        passed += ok
        failed += not ok
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
