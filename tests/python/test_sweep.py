"""exodyn.sweep (docs/sweep.md): the same study, ids and table as exosim sweep, on exosim's
thread pool and on a Dask LocalCluster; Parquet through pyarrow."""

import csv
import io
import math
import os

import pytest

import exodyn
from conftest import SOURCE_DIR, exosim

STUDIES = SOURCE_DIR / "tests" / "cli" / "study"
GRID = STUDIES / "grid.yaml"


def exosim_table(study, out):
    exosim("sweep", study, "-o", out, "-q", "-j", "2")
    with open(os.path.join(out, "results.csv")) as f:
        return f.read()


def without_wall_time(text):
    rows = list(csv.reader(io.StringIO(text)))
    k = rows[0].index("wall_time:f64")
    return [r[:k] + r[k + 1:] for r in rows]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    return exosim_table(GRID, str(tmp_path_factory.mktemp("exosim") / "grid"))


def test_runs_are_exosims():
    listed = list(csv.reader(io.StringIO(exosim("sweep", GRID, "--dry-run").stdout)))[1:]
    runs = exodyn.study_runs(GRID)
    assert [(int(r[0]), r[1]) for r in listed] == [(i, rid) for i, rid, _ in runs]
    assert runs[5][2] == {"links[0].mass": listed[5][2], "F0": listed[5][3], "links[0].stiffness": listed[5][4]}
    third = exodyn.study_runs(GRID, shard="3/3")
    assert [rid for _, rid, _ in third] == [r[1] for r in listed if int(r[1], 16) % 3 == 2]


def test_thread_pool_equals_exosim(reference, tmp_path):
    res = exodyn.sweep(GRID, threads=2, out=tmp_path / "py")
    assert without_wall_time(res.text) == without_wall_time(reference)
    assert len(res) == 24 and res.columns[:2] == ["index", "id"]
    assert all(s == "completed" for s in res.column("status"))
    assert (tmp_path / "py" / "journal.csv").exists()
    # resumed: nothing to run, the same table
    again = exodyn.sweep(GRID, out=tmp_path / "py", resume=True)
    assert without_wall_time(again.text) == without_wall_time(reference)


def test_dask_local_cluster_equals_exosim(reference, tmp_path):
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError as e:
        pytest.fail(f"dask.distributed is missing ({e}): tools/setup.sh installs python3-dask and python3-distributed")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        res = exodyn.sweep(GRID, client=client, out=tmp_path / "dask", chunk=5)
    assert without_wall_time(res.text) == without_wall_time(reference)
    with open(tmp_path / "dask" / "results.csv") as f:
        assert f.read() == res.text


def test_parquet(reference, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet", reason="pyarrow is not installed (pip install pyarrow): "
                                                       "the Parquet output is not tested")
    res = exodyn.sweep(GRID, threads=2, parquet=tmp_path / "grid.parquet")
    t = pq.read_table(tmp_path / "grid.parquet")
    assert t.column_names == res.columns
    assert str(t.schema.field("index").type) == "int64" and str(t.schema.field("W_in").type) == "double"
    assert str(t.schema.field("status").type) == "string"
    ref = list(csv.reader(io.StringIO(reference)))
    k = ref[0].index("W_in:f64")
    assert t.column("W_in").to_pylist() == [float(r[k]) for r in ref[1:]]  # bit for bit


def test_failed_runs_are_rows():
    res = exodyn.sweep(STUDIES / "failing.yaml", threads=2)
    status = res.column("status")
    assert sorted(set(status)) == ["completed", "failed", "invalid", "singular"]
    w = res.column("W_in")
    assert all(math.isnan(x) == (s != "completed") for x, s in zip(w, status))


def test_bad_study_is_located():
    with pytest.raises(exodyn.StudyError) as e:
        exodyn.sweep(SOURCE_DIR / "tests" / "cli" / "study_bad" / "design.yaml")
    assert e.value.exit_code == 2
    first = e.value.diagnostics[0]
    assert (first.line, first.column, first.key_path) == (4, 5, "parameters[0]")
    assert "a distribution needs a random or lhs design" in first.message


def test_study_file_size_cap(tmp_path):
    """A study file over 16 MiB (a config's cap) is refused unread, as exosim sweep refuses it
    (exit 4, the same message), rather than filling memory; one at the cap is read."""
    big = tmp_path / "big.yaml"
    cap = 16 << 20
    with open(big, "w") as f:
        f.write(f"config: {GRID}\n")
        f.write("#" * (cap - f.tell()) + "\n")  # cap + 1 bytes
    assert big.stat().st_size == cap + 1
    with pytest.raises(exodyn.StudyError) as e:
        exodyn.study_runs(big)
    assert e.value.exit_code == 4
    message = f"cannot read '{big}': more than 16 MiB, the most a study file may have"
    assert str(e.value) == message
    r = exosim("sweep", big, "--dry-run", check=False)
    assert (r.returncode, r.stderr.strip()) == (4, "exosim: " + message)
    # One byte less is within the cap: read, then refused as a study (exit 2), not for its size.
    with open(big, "r+") as f:
        f.truncate(cap)
    with pytest.raises(exodyn.StudyError) as e:
        exodyn.study_runs(big)
    assert e.value.exit_code == 2 and "16 MiB" not in str(e.value)


def test_inverse_study_equals_exosim(tmp_path):
    """A study with `inverse` (each run exosim inverse of a motion): the same table from exodyn.sweep
    on its thread pool and on a Dask LocalCluster as from exosim sweep."""
    study = STUDIES / "inverse.yaml"
    want = without_wall_time(exosim_table(study, str(tmp_path / "exosim")))
    assert any(c.startswith("inverse.peak.") for c in want[0])
    assert without_wall_time(exodyn.sweep(study, threads=2).text) == want
    from dask.distributed import Client, LocalCluster
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        assert without_wall_time(exodyn.sweep(study, client=client, chunk=2).text) == want
