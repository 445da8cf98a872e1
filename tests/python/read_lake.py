#!/usr/bin/env python3
"""Check that susplab's Parquet outputs are readable outside Rust.

Usage: python3 tests/python/read_lake.py DATA_DIR
       python3 tests/python/read_lake.py --self-test

Every ``*.parquet`` file under ``DATA_DIR/experiments/`` (searched
recursively, following symlinked files and directories) is read with polars
and with pandas (pyarrow engine). For each file the script checks that

* both libraries read it and agree on the row count and the column names;
* its Parquet key-value metadata has ``susplab.experiment``,
  ``susplab.stage``, ``susplab.key`` and ``susplab.params``, and
  ``susplab.params`` is valid JSON;
* no file is called ``controller.parquet`` (the thesis pipeline's lookup
  table is in ``controllers.parquet``), and a ``controllers`` table has the
  long schema of ``CONTROLLERS_COLUMNS`` with the thesis' entry
  ``semi_active`` of law ``lookup_table`` and without a baseline.

It prints one line per file, then a summary line ``N passed, M failed``. The
exit status is 0 only when at least one file was found and none failed; a
problem that stops the check before any file is read (no experiments/
directory, no file found, a reader library missing) is reported on stderr and
counted as one failure (``0 passed, 1 failed``).

``python3 tests/python/read_lake.py --self-test`` checks the checker itself
without any Rust: it writes small Parquet files with pyarrow (good ones, one
reached through a symlink, and bad ones) into a temp directory and verifies
the verdicts and the exit status.

Needs: polars, pandas, pyarrow.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

REQUIRED_KEYS = (
    b"susplab.experiment",
    b"susplab.stage",
    b"susplab.key",
    b"susplab.params",
)

# The columns every `controllers` table has, in order.
CONTROLLERS_COLUMNS = [
    "controller", "law", "course", "mass_kg", "part", "metric", "mean",
    "ci95_low", "ci95_high", "min", "max", "n_seeds", "baseline",
    "improvement_pct", "improvement_ci95_low", "improvement_ci95_high",
    "comfort", "model", "corner", "unit",
]


def check_controllers(df_pd) -> None:
    """Raises unless `df_pd` is a `controllers` table (module doc)."""
    cols = [str(c) for c in df_pd.columns]
    if cols != CONTROLLERS_COLUMNS:
        raise RuntimeError(f"controllers columns {cols}, expected {CONTROLLERS_COLUMNS}")
    thesis = df_pd[df_pd["controller"] == "semi_active"]
    if not (thesis["law"] == "lookup_table").all():
        raise RuntimeError("semi_active rows of a law other than lookup_table")
    if not thesis["baseline"].isna().all():
        raise RuntimeError("semi_active rows with a baseline")


def find_files(experiments: Path) -> list[Path]:
    """All *.parquet files below `experiments`, following symlinks, sorted."""
    found = []
    seen_dirs = set()
    for dirpath, dirnames, filenames in os.walk(experiments, followlinks=True):
        # Guard against symlink loops.
        real = os.path.realpath(dirpath)
        if real in seen_dirs:
            dirnames[:] = []
            continue
        seen_dirs.add(real)
        dirnames.sort()
        for name in filenames:
            if name.endswith(".parquet") and not name.startswith("."):
                found.append(Path(dirpath) / name)
    return sorted(found)


def check_file(path: Path, pl, pd, pq) -> str:
    """Returns a one-line description; raises on any failure."""
    if not path.is_file():
        raise RuntimeError("not a regular file (dangling symlink?)")
    if path.name == "controller.parquet":
        raise RuntimeError("controller.parquet: its rows are in controllers.parquet")

    meta = pq.read_metadata(path).metadata or {}
    missing = [k.decode() for k in REQUIRED_KEYS if k not in meta]
    if missing:
        raise RuntimeError(f"metadata lacks {', '.join(missing)}")
    try:
        json.loads(meta[b"susplab.params"].decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise RuntimeError(f"susplab.params is not valid JSON: {e}") from e

    df_pl = pl.read_parquet(path)
    df_pd = pd.read_parquet(path, engine="pyarrow")
    rows_pl, rows_pd = df_pl.height, len(df_pd.index)
    if rows_pl != rows_pd:
        raise RuntimeError(f"polars reads {rows_pl} rows but pandas {rows_pd}")
    cols_pl = list(df_pl.columns)
    cols_pd = [str(c) for c in df_pd.columns]
    if cols_pl != cols_pd:
        raise RuntimeError(f"polars sees columns {cols_pl} but pandas {cols_pd}")

    stage = meta[b"susplab.stage"].decode("utf-8", "replace")
    if stage == "controllers":
        check_controllers(df_pd)
    key = meta[b"susplab.key"].decode("utf-8", "replace")
    return f"stage={stage} key={key[:12]} rows={rows_pl} cols={len(cols_pl)}"


def self_test() -> int:
    """Exercises `main` on files written here with pyarrow; no Rust involved."""
    import contextlib
    import io
    import tempfile

    import pyarrow as pa
    import pyarrow.parquet as pq

    def write(path: Path, params: str | None, with_meta: bool = True) -> None:
        table = pa.table({"seed": [1, 2, 3], "rms": [0.5, float("nan"), -0.0]})
        if with_meta:
            table = table.replace_schema_metadata(
                {
                    "susplab.experiment": "selftest",
                    "susplab.stage": "simulate",
                    "susplab.key": "ab" * 32,
                    "susplab.params": params,
                    "susplab.inputs": "[]",
                }
            )
        path.parent.mkdir(parents=True, exist_ok=True)
        pq.write_table(table, path)

    def run(root: Path) -> tuple[int, list[str]]:
        out = io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
            code = main(["read_lake.py", str(root)])
        return code, out.getvalue().splitlines()

    checks = []
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        lake_file = root / "lake" / "simulate" / ("ab" * 32 + ".parquet")
        write(lake_file, '{"speed": 20}')
        exp = root / "experiments" / "demo"
        write(exp / "copy.parquet", '{"speed": 20}')
        exp.mkdir(parents=True, exist_ok=True)
        (exp / "linked.parquet").symlink_to(lake_file)
        write(exp / "nested" / "no_meta.parquet", None, with_meta=False)
        write(exp / "bad_params.parquet", "{not json")
        write(exp / "controller.parquet", '{"speed": 20}')

        code, lines = run(root)
        checks.append(("mixed dir fails", code == 1))
        checks.append(("mixed dir summary", lines[-1:] == ["2 passed, 3 failed"]))
        checks.append(("one line per file", len(lines) == 6))

        (exp / "nested" / "no_meta.parquet").unlink()
        (exp / "bad_params.parquet").unlink()
        (exp / "controller.parquet").unlink()
        code, lines = run(root)
        checks.append(("good dir passes", code == 0))
        checks.append(("good dir summary", lines[-1:] == ["2 passed, 0 failed"]))

        for p in exp.glob("*.parquet"):
            p.unlink()
        code, lines = run(root)
        checks.append(("empty dir fails", code != 0))
        code, lines = run(root / "does-not-exist")
        checks.append(("missing dir fails", code != 0))

    ok = 0
    for name, good in checks:
        print(f"{'ok  ' if good else 'FAIL'} self-test: {name}")
        ok += good
    print(f"{ok} passed, {len(checks) - ok} failed")
    return 0 if ok == len(checks) else 1


def main(argv: list[str]) -> int:
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 2:
        print("usage: read_lake.py DATA_DIR | --self-test", file=sys.stderr)
        return 2
    experiments = Path(argv[1]) / "experiments"
    if not experiments.is_dir():
        print(f"error: {experiments} is not a directory", file=sys.stderr)
        print("0 passed, 1 failed")
        return 1

    try:
        import pandas as pd
        import polars as pl
        import pyarrow.parquet as pq
    except ImportError as e:
        print(
            f"error: {e}; install the readers with `pip install polars pandas pyarrow`",
            file=sys.stderr,
        )
        print("0 passed, 1 failed")
        return 1

    files = find_files(experiments)
    if not files:
        print(f"error: no *.parquet file found under {experiments}", file=sys.stderr)
        print("0 passed, 1 failed")
        return 1

    passed = failed = 0
    for path in files:
        shown = path.relative_to(experiments)
        try:
            desc = check_file(path, pl, pd, pq)
        except Exception as e:  # report every failure, then go on
            failed += 1
            print(f"FAIL {shown}: {type(e).__name__}: {e}")
        else:
            passed += 1
            print(f"ok   {shown}: {desc}")

    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
