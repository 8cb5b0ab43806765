"""exodyn.sweep: design studies (docs/sweep.md), on exosim sweep's thread pool or a Dask cluster.

The study is loaded, checked and expanded into its runs by exosim's own C++ code (the same
ids as `exosim sweep`); each run's row is made by that code too, so that the table is
exosim sweep's, cell for cell (wall_time aside, a measurement).
"""

from __future__ import annotations

import csv as _csv
import io as _io
import math as _math
import os as _os
import shutil as _shutil
import tempfile as _tempfile
from typing import Any, Optional, Sequence

from . import _exodyn


class StudyError(ValueError):
    """A study that exosim sweep would refuse (exit 2), or whose config cannot be read (4):
    every located message, as exosim prints them (``diagnostics``: exodyn.Diagnostic)."""

    def __init__(self, diagnostics, exit_code: int):
        from . import Diagnostic

        self.diagnostics = [Diagnostic(*d) for d in diagnostics]
        self.exit_code = exit_code
        super().__init__("\n".join(d.text for d in self.diagnostics))


class SweepResult:
    """The results table of a study: one row per run (index, id, the parameters, status,
    message, wall_time, the metrics), in design order, as exosim sweep writes it.

    ``columns`` the names, ``types`` their types ("int", "str", "f64"), ``rows`` a list of
    tuples (f64 cells are floats, NaN where the table's cell is empty), ``text`` the CSV.
    """

    def __init__(self, text: str, path: Optional[str] = None):
        self.text = text
        self.path = path
        reader = _csv.reader(_io.StringIO(text))
        header = next(reader)
        self.columns = [h.rpartition(":")[0] for h in header]
        self.types = [h.rpartition(":")[2] for h in header]
        conv = {"int": int, "str": str, "f64": lambda v: float(v) if v != "" else _math.nan}
        fs = [conv[t] for t in self.types]
        self.rows = [tuple(f(v) for f, v in zip(fs, r)) for r in reader]

    def __len__(self) -> int:
        return len(self.rows)

    def column(self, name: str) -> list:
        k = self.columns.index(name)
        return [r[k] for r in self.rows]

    def to_dict(self) -> dict:
        """{column: list of values}."""
        return {c: [r[k] for r in self.rows] for k, c in enumerate(self.columns)}

    def to_pandas(self):
        """A pandas DataFrame (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("SweepResult.to_pandas needs pandas (pip install pandas)") from e
        return pd.DataFrame(self.rows, columns=self.columns)

    def to_arrow(self):
        """A pyarrow Table: int64, string and float64 columns (an empty cell: null)."""
        try:
            import pyarrow as pa
        except ImportError as e:
            raise ImportError("SweepResult.to_arrow/to_parquet need pyarrow (pip install pyarrow)") from e
        kinds = {"int": pa.int64(), "str": pa.string(), "f64": pa.float64()}
        arrays = []
        for k, (c, t) in enumerate(zip(self.columns, self.types)):
            vals = [r[k] for r in self.rows]
            if t == "f64":
                vals = [None if _math.isnan(v) else v for v in vals]
            arrays.append(pa.array(vals, type=kinds[t]))
        return pa.Table.from_arrays(arrays, names=self.columns)

    def to_parquet(self, path) -> None:
        """Writes the table as Parquet (pyarrow), for pandas and polars (read_parquet)."""
        import pyarrow.parquet as pq

        pq.write_table(self.to_arrow(), _os.fspath(path))

    def __repr__(self) -> str:
        return f"<exodyn.SweepResult: {len(self.rows)} runs x {len(self.columns)} columns>"


def _load(study) -> Any:
    path = _os.fspath(study)
    raw, diags, code = _exodyn._load_study(path)
    if raw is None:
        raise StudyError(diags, code)
    return raw


def _shard(shard) -> tuple:
    if shard is None:
        return 1, 1
    if isinstance(shard, str):
        k, _, n = shard.partition("/")
        shard = (int(k), int(n))
    k, n = shard
    if not (1 <= k <= n):
        raise ValueError(f"shard: expected (K, N) with 1 <= K <= N, found {shard!r}")
    return int(k), int(n)


_WORKER_STUDIES: dict = {}


def _dask_task(study_path: str, mtime: float, indexes: Sequence[int]) -> list:
    """On a Dask worker: (index, row) for each run, by exosim sweep's C++ code; the study is
    loaded once per worker process (and again if the file changed)."""
    key = (study_path, mtime)
    raw = _WORKER_STUDIES.get(key)
    if raw is None:
        raw = _WORKER_STUDIES[key] = _load(study_path)
    return raw.run_rows(list(indexes))


def study_runs(study, shard=None) -> list:
    """The runs of a study, as `exosim sweep --dry-run` lists them: (index, id, {parameter:
    value cell}) for each run in the shard, in design order."""
    raw = _load(study)
    k, n = _shard(shard)
    names = [h.rpartition(":")[0] for h in raw.header.split(",")]
    params = names[2:names.index("status")]
    return [(i, rid, dict(zip(params, cells))) for i, rid, cells in raw.points(k, n)]


def sweep(study, client=None, *, out: Optional[str] = None, threads: Optional[int] = None, shard=None,
          resume: bool = False, save_trajectories: bool = False, parquet=None, chunk: Optional[int] = None) -> SweepResult:
    """Runs a design study (docs/sweep.md) and returns its table (SweepResult).

    Without ``client``: exosim sweep itself, on its C++ thread pool (``threads``, default the
    number of CPUs), into the directory ``out`` (journal.csv, results.csv, runs/ with
    ``save_trajectories``; default a temporary directory, removed afterwards), ``resume`` as
    exosim sweep --resume. Ctrl-C starts no further run and raises KeyboardInterrupt once
    the running ones are recorded.

    With a ``dask.distributed`` Client: the same runs (the ids of the same expansion) as
    tasks of ``chunk`` runs each (default: about four tasks per worker thread), each row
    made on a worker by the same C++ code, gathered into the same table; written to
    ``out``/results.csv when ``out`` is given. The study file and its config must be
    readable at the same path on the workers (a shared file system on a cluster).

    ``shard``: "K/N" or (K, N), as --shard. ``parquet``: also write the table there as Parquet.
    Raises StudyError for a bad study.
    """
    raw = _load(study)
    k, n = _shard(shard)
    if client is None:
        if threads is None:
            threads = _os.cpu_count() or 1
        if not isinstance(threads, int) or isinstance(threads, bool) or threads < 1:
            raise ValueError(f"threads must be a positive int, found {threads!r}")
        tmp = None
        if out is None:
            tmp = out = _tempfile.mkdtemp(prefix="exodyn_sweep_")
        try:
            code, error, done, failed, skipped, interrupted, table = _exodyn._sweep(
                raw, _os.fspath(out), threads, k, n, bool(resume), bool(save_trajectories))
            if code != 0:
                raise (OSError if code == 4 else ValueError)(f"exosim sweep: {error}")
            with open(table) as f:
                result = SweepResult(f.read(), None if tmp else table)
        finally:
            if tmp:
                _shutil.rmtree(tmp, ignore_errors=True)
    else:
        indexes = [i for i, _, _ in raw.points(k, n)]
        if chunk is None:
            try:
                workers = sum(client.nthreads().values())
            except Exception:  # pragma: no cover - an unusual client
                workers = 1
            chunk = max(1, len(indexes) // (4 * max(1, workers)))
        path = _os.path.abspath(_os.fspath(study))
        mtime = _os.path.getmtime(path)
        chunks = [indexes[i:i + chunk] for i in range(0, len(indexes), chunk)]
        futures = client.map(_dask_task, [path] * len(chunks), [mtime] * len(chunks), chunks, pure=False)
        rows = []
        for part in client.gather(futures):
            rows.extend(part)
        rows.sort()
        text = raw.header + "\n" + "".join(r for _, r in rows)
        table = None
        if out is not None:
            _os.makedirs(out, exist_ok=True)
            table = _os.path.join(_os.fspath(out), "results.csv")
            fd, tmp_path = _tempfile.mkstemp(prefix=".results.csv.", dir=_os.fspath(out))
            with _os.fdopen(fd, "w") as f:
                f.write(text)
            _os.replace(tmp_path, table)
        result = SweepResult(text, table)
    if parquet is not None:
        result.to_parquet(parquet)
    return result
