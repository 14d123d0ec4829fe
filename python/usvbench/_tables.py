"""The CSV tables of an output folder as pandas frames, or numpy structured arrays
without pandas (docs/python.md, "Tables")."""

import csv
import os

import numpy as np

try:
    import pandas as _pd
except ImportError:  # pandas is optional
    _pd = None


def _column(values):
    """A column's values as int64, else uint64 (the 64-bit seeds), else float64 (empty cells
    NaN), else str."""
    for dtype in (np.int64, np.uint64):
        try:
            return np.array([int(v) for v in values], dtype=dtype)
        except (ValueError, OverflowError):
            pass
    try:
        return np.array([float(v) if v != "" else float("nan") for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=str)


def read_structured(path):
    """One CSV file as a numpy structured array, one field per column. Numbers are
    parsed by Python's float(), which rounds correctly: the shortest round-trip
    text the CLI writes comes back bit for bit."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        return np.zeros(0, dtype=[])
    header, body = rows[0], rows[1:]
    cols = [_column([r[i] if i < len(r) else "" for r in body]) for i in range(len(header))]
    out = np.empty(len(body), dtype=[(name, c.dtype) for name, c in zip(header, cols)])
    for name, c in zip(header, cols):
        out[name] = c
    return out


def read_table(path, use_pandas=None):
    """A pandas DataFrame when pandas is importable (and use_pandas is not False),
    else a numpy structured array."""
    if use_pandas is None:
        use_pandas = _pd is not None
    if use_pandas:
        if _pd is None:
            raise ImportError("usvbench: use_pandas=True but pandas is not importable")
        # round_trip: correctly rounded like float(), so the values are the CLI's bits.
        return _pd.read_csv(path, float_precision="round_trip", keep_default_na=True)
    return read_structured(path)


def read_tables(folder, use_pandas=None):
    """Every CSV table of an output folder, by file name without .csv. The journals
    (*.journal.csv) are the resumable commands' working files, not results: left out."""
    tables = {}
    for name in sorted(os.listdir(folder)):
        path = os.path.join(folder, name)
        if name.endswith(".csv") and not name.endswith(".journal.csv") and os.path.isfile(path):
            tables[name[: -len(".csv")]] = read_table(path, use_pandas)
    return tables
