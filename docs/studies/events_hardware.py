"""The events on real hardware: experiments/events_hardware.yaml's table.

Reads data/experiments/events_hardware/controllers.parquet (written by
`make events-hardware`) and prints, per course, for the passive car and
the two laws on each of the three corners (linear: the thesis' point-
contact car; hardware: stops, a unilateral tyre enveloping the obstacle
over a 0.25 m patch; mr: the same with the MR damper), the shock metrics
of ISO 2631-1 (VDV, MTVV), the peak body acceleration, the peak stop force,
the time airborne and the least tyre load, and each law's VDV change
against the passive car on the same corner. The events are deterministic
(one profile), so the values carry no interval.

    python3 docs/studies/events_hardware.py
"""

import sys

import polars as pl

TABLE = "data/experiments/events_hardware/controllers.parquet"
VARIANTS = ["linear", "hardware", "mr"]
LAWS = ["passive", "skyhook_continuous", "sh_add"]
COLUMNS = [
    ("vdv", "VDV [m/s^1.75]", "{:.3f}"),
    ("mtvv", "MTVV [m/s²]", "{:.3f}"),
    ("peak_sprung_accel", "peak body accel [m/s²]", "{:.2f}"),
    ("stop_force_peak_n", "peak stop force [N]", "{:.0f}"),
    ("time_airborne_s", "airborne [s]", "{:.3f}"),
    ("min_tire_load", "least tyre load [N]", "{:.0f}"),
]


def main():
    try:
        t = pl.read_parquet(TABLE)
    except FileNotFoundError:
        sys.exit(f"no {TABLE}: run `make events-hardware` first")
    t = t.filter(pl.col("part") == "whole")
    for course in ["pothole", "kerb_step", "speed_bump", "measured"]:
        print(f"\n### {course}\n")
        head = ["law", "corner"] + [c[1] for c in COLUMNS] + ["VDV vs passive"]
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for law in LAWS:
            for v in VARIANTS:
                row = [law, v]
                vals = {}
                for metric, _, fmt in COLUMNS:
                    x = t.filter(
                        (pl.col("course") == course)
                        & (pl.col("controller") == law)
                        & (pl.col("variant") == v)
                        & (pl.col("metric") == metric)
                    )["mean"]
                    vals[metric] = x[0] if len(x) else None
                    row.append("—" if vals[metric] is None else fmt.format(vals[metric]))
                base = t.filter(
                    (pl.col("course") == course)
                    & (pl.col("controller") == "passive")
                    & (pl.col("variant") == v)
                    & (pl.col("metric") == "vdv")
                )["mean"][0]
                row.append(f"{100 * (vals['vdv'] - base) / base:+.1f} %" if law != "passive" else "baseline")
                print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
