"""The ranking of the laws on each corner of experiments/real_damper.yaml.

Reads the run tables of the three variants (linear, stops_tyre,
real_damper) under data/experiments/real_damper/ and prints, per course
and metric (comfort: ISO 2631-1 weighted RMS body acceleration a_w;
road holding: RMS dynamic tyre load), each law's rank, mean and the 95 %
t-interval over the 8 seeds of its paired difference from the variant's
passive baseline, then every pair of laws whose order differs between
the linear corner and another one, with the paired interval of their
difference on each. Run after `make real-damper`:

    python3 docs/studies/real_damper.py
"""

import glob
import math
import os
import sys

import polars as pl

ROOT = "data/experiments/real_damper"
VARIANTS = ["linear", "stops_tyre", "real_damper"]
METRICS = {
    "sprung_accel_weighted_rms": "a_w [m/s²]",
    "dynamic_tire_load_rms": "dynamic tyre load RMS [N]",
}
EVENTS = ["time_airborne_s", "stop_contact_s", "lift_off_samples", "rattle_exceedance_samples"]
# Two-sided 95 % Student t quantiles by degrees of freedom.
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365,
       8: 2.306, 9: 2.262, 10: 2.228, 15: 2.131, 20: 2.086, 30: 2.042}


def t95(df):
    return T95.get(df) or T95[min(T95, key=lambda k: abs(k - df))]


def runs(variant):
    rows = []
    for f in glob.glob(f"{ROOT}/{variant}/control_run/*.parquet"):
        name = os.path.basename(f)[: -len(".parquet")]
        law = name.rsplit("_", 3)[0]
        t = pl.read_parquet(f).filter(
            (pl.col("part") == "whole") & pl.col("metric").is_in(list(METRICS) + EVENTS)
        )
        rows.append(t.with_columns(pl.lit(law).alias("law")))
    if not rows:
        sys.exit(f"no run tables under {ROOT}/{variant}: run `make real-damper` first")
    return pl.concat(rows).select(["law", "course", "seed", "metric", "value"])


def interval(d):
    n = len(d)
    m = sum(d) / n
    s = math.sqrt(sum((x - m) ** 2 for x in d) / (n - 1)) if n > 1 else float("nan")
    h = t95(n - 1) * s / math.sqrt(n)
    return m, m - h, m + h


def per_seed(t, law, course, metric):
    x = t.filter((pl.col("law") == law) & (pl.col("course") == course) & (pl.col("metric") == metric))
    return dict(zip(x["seed"].to_list(), x["value"].to_list()))


def events(tables):
    """How many runs leave the road or meet a stop on each corner."""
    print("\n### Runs that leave the road or meet a stop (whole course, after settling)\n")
    print("| corner | runs | airborne > 0 | on a stop > 0 | bilateral tyre in tension (lift_off_samples > 0) | stroke past ±rattle space |")
    print("|---|---:|---:|---:|---:|---:|")
    for v in VARIANTS:
        t = tables[v]
        n = t.filter(pl.col("metric") == "lift_off_samples").height
        count = lambda m: t.filter((pl.col("metric") == m) & (pl.col("value") > 0)).height
        air = count("time_airborne_s") if v != "linear" else "n/a"
        stop = count("stop_contact_s") if v != "linear" else "n/a"
        print(f"| {v} | {n} | {air} | {stop} | {count('lift_off_samples')} | {count('rattle_exceedance_samples')} |")
    for v in VARIANTS[1:]:
        t = tables[v]
        print(f"\n{v}, by law: runs airborne / on a stop (of 24: 3 courses × 8 seeds)\n")
        laws = sorted(t["law"].unique().to_list())
        row = []
        for law in laws:
            x = t.filter(pl.col("law") == law)
            a = x.filter((pl.col("metric") == "time_airborne_s") & (pl.col("value") > 0)).height
            s_ = x.filter((pl.col("metric") == "stop_contact_s") & (pl.col("value") > 0)).height
            row.append(f"{law} {a}/{s_}")
        print(", ".join(row))


def main():
    tables = {v: runs(v) for v in VARIANTS}
    events(tables)
    laws = sorted(tables["linear"]["law"].unique().to_list())
    courses = sorted(tables["linear"]["course"].unique().to_list())
    for metric, label in METRICS.items():
        for course in courses:
            print(f"\n### {label}, {course}\n")
            order = {}
            print("| law | " + " | ".join(f"{v}: rank, mean, vs passive [95 % paired]" for v in VARIANTS) + " |")
            print("|---|" + "---|" * len(VARIANTS))
            cells = {law: [] for law in laws}
            for v in VARIANTS:
                t = tables[v]
                base = per_seed(t, "passive", course, metric)
                means = {}
                for law in laws:
                    x = per_seed(t, law, course, metric)
                    means[law] = sum(x.values()) / len(x)
                    d = [100.0 * (x[s] / base[s] - 1.0) for s in sorted(x)]
                    m, lo, hi = interval(d)
                    cells[law].append((means[law], m, lo, hi))
                ranked = sorted(laws, key=lambda l: means[l])
                order[v] = ranked
                for law in laws:
                    cells[law][-1] = (ranked.index(law) + 1,) + cells[law][-1]
            for law in sorted(laws, key=lambda l: order["linear"].index(l)):
                row = " | ".join(
                    f"{r}, {mean:.4g}, {m:+.1f} % [{lo:+.1f}, {hi:+.1f}]"
                    for r, mean, m, lo, hi in cells[law]
                )
                print(f"| {law} | {row} |")
            print()
            for v in VARIANTS[1:]:
                swaps = []
                lin, other = order["linear"], order[v]
                for i, a in enumerate(lin):
                    for b in lin[i + 1:]:
                        if other.index(a) > other.index(b):
                            swaps.append((a, b))
                if not swaps:
                    print(f"- {v}: the same order as on the linear corner.")
                    continue
                print(f"- {v}: {len(swaps)} pair(s) change order (paired difference a − b over seeds, 95 %):")
                for a, b in swaps:
                    parts = []
                    for w in ("linear", v):
                        xa, xb = per_seed(tables[w], a, course, metric), per_seed(tables[w], b, course, metric)
                        m, lo, hi = interval([xa[s] - xb[s] for s in sorted(xa)])
                        parts.append(f"{w} {m:+.4g} [{lo:+.4g}, {hi:+.4g}]")
                    print(f"  - {a} vs {b}: " + "; ".join(parts))


if __name__ == "__main__":
    main()
