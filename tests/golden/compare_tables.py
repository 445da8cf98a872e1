#!/usr/bin/env python3
"""Compares the published tables of two runs of the shipped experiments.

    compare_tables.py OLD_DIR NEW_DIR

Each directory holds `<experiment>/...*.parquet` (a `data/experiments`
folder). For every table of OLD: the same table must exist in NEW, every
column of OLD must be in NEW with the same type, and every row of OLD
(restricted to OLD's columns) must be in NEW as often as in OLD, values
equal bit for bit after decoding (NaN equals NaN). Rows and columns may be
added; none may change or disappear. Exit 0 when all hold, 1 otherwise.
Read with pyarrow, a reader independent of the engine's own.
"""
import collections
import math
import os
import struct
import sys

import pyarrow.parquet as pq


def tables(root):
    out = {}
    for d, _, files in os.walk(root, followlinks=True):
        for f in files:
            if f.endswith(".parquet"):
                p = os.path.join(d, f)
                out[os.path.relpath(p, root)] = p
    return out


def cell(v):
    if isinstance(v, float):
        if math.isnan(v):
            return ("nan",)
        return ("f", struct.pack("<d", v))
    return v


def rows(t, cols):
    data = [t.column(c).to_pylist() for c in cols]
    return collections.Counter(tuple(cell(x) for x in r) for r in zip(*data))


def main(old_root, new_root):
    old, new = tables(old_root), tables(new_root)
    bad = 0
    same = added = 0
    for rel in sorted(old):
        if rel not in new:
            print(f"MISSING  {rel}")
            bad += 1
            continue
        a, b = pq.read_table(old[rel]), pq.read_table(new[rel])
        problems = []
        for f in a.schema:
            if f.name not in b.schema.names:
                problems.append(f"column {f.name} is gone")
            elif b.schema.field(f.name).type != f.type:
                problems.append(f"column {f.name} is {b.schema.field(f.name).type}, was {f.type}")
        if not problems:
            cols = a.schema.names
            ra, rb = rows(a, cols), rows(b, cols)
            lost = ra - rb
            if lost:
                n = sum(lost.values())
                example = next(iter(lost))
                problems.append(
                    f"{n} of {a.num_rows} rows changed or disappeared, e.g. "
                    + ", ".join(f"{c}={v!r}" for c, v in zip(cols, example) if not isinstance(v, tuple))
                )
        if problems:
            print(f"DIFFERENT {rel}: " + "; ".join(problems))
            bad += 1
        elif b.num_rows > a.num_rows or b.num_columns > a.num_columns:
            print(f"added    {rel}: {a.num_rows} -> {b.num_rows} rows, {a.num_columns} -> {b.num_columns} columns")
            added += 1
        else:
            same += 1
    for rel in sorted(set(new) - set(old)):
        print(f"new      {rel}")
    print(f"golden-all: {same} identical, {added} with rows or columns added, {bad} changed or missing, of {len(old)} tables")
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
