"""Design studies from Python, on one machine or on a Dask cluster.

``run(study, client=None, out=None)`` runs every variant of a study file (a path or
its TOML text) and returns a pandas DataFrame with the columns of ``tailsit study
--out``: index, key, status, message, the parameters, every metric and verdict
(sorted), seconds. With a ``dask.distributed.Client`` the variants are sent to the
workers in chunks (each worker imports this wheel and computes its chunk on one
thread), so scheduling costs a few milliseconds per chunk against seconds of compute.
The same study gives the same rows locally and on a cluster (only ``seconds``, the
wall time, differs). ``out`` writes the DataFrame as Parquet (pyarrow).

Dask is optional: ``pip install "tailsit[dask]"`` (or ``./crates/py[dask]``).
"""
from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Sequence

from . import _tailsit

__all__ = ["run", "size", "rows_of", "to_frame"]


def _load(study: "str | os.PathLike[str]") -> tuple:
    s = os.fspath(study)
    if "\n" not in s and os.path.exists(s):
        with open(s, encoding="utf-8") as f:
            return f.read(), os.path.dirname(os.path.abspath(s))
    return s, os.getcwd()


def size(study) -> int:
    """Number of variants of a study."""
    text, base = _load(study)
    return _tailsit.study_size(text, base)


def rows_of(text: str, base_dir: str, indices: Sequence[int], threads: int = 1) -> List[Dict[str, Any]]:
    """The rows of some variants (what a Dask worker runs)."""
    return _tailsit.study_rows(text, base_dir, list(indices), threads)


def to_frame(rows: List[Dict[str, Any]]):
    """Rows as a pandas DataFrame with the CLI's column order (NaN for missing numbers)."""
    import math

    import pandas as pd

    params = sorted({k for r in rows for k in r["parameters"]})
    metrics = sorted({k for r in rows for k in r["metrics"]})
    verdicts = sorted({k for r in rows for k in r["verdicts"]})
    nan = math.nan

    def num(x):
        return nan if x is None else float(x)

    data: Dict[str, list] = {
        "index": [int(r["index"]) for r in rows],
        "key": [r["key"] for r in rows],
        "status": [r["status"] for r in rows],
        "message": [r["message"] for r in rows],
    }
    for k in params:
        data[k] = [num(r["parameters"].get(k)) for r in rows]
    for k in metrics:
        data[k] = [num(r["metrics"].get(k)) for r in rows]
    for k in verdicts:
        data[k] = [r["verdicts"].get(k, "") for r in rows]
    data["seconds"] = [float(r["seconds"]) for r in rows]
    return pd.DataFrame(data).sort_values("index", kind="stable").reset_index(drop=True)


def run(study, client=None, out: Optional["str | os.PathLike[str]"] = None, chunk_size: Optional[int] = None, threads: int = 0):
    """Runs a study: locally (all cores, ``threads``) or on a Dask ``client``."""
    text, base = _load(study)
    n = _tailsit.study_size(text, base)
    indices = list(range(n))
    if client is None:
        rows = _tailsit.study_rows(text, base, indices, threads)
    else:
        workers = max(1, len(client.scheduler_info().get("workers", {})) or 1)
        chunk = chunk_size or max(1, -(-n // (4 * workers)))
        chunks = [indices[i : i + chunk] for i in range(0, n, chunk)]
        futures = client.map(rows_of, [text] * len(chunks), [base] * len(chunks), chunks, pure=False)
        rows = [r for part in client.gather(futures) for r in part]
    df = to_frame(rows)
    if out is not None:
        df.to_parquet(os.fspath(out), index=False)
    return df
