"""Simulations from Python: exodyn.run gives exosim run's rows and summary, bit for bit, on
every example (examples/*.yaml and examples/gait/*.yaml); simulate() of the same system gives the same; failures raise SimulationError
with exosim's message."""

import json
import math

import numpy as np
import pytest

import exodyn
from conftest import SOURCE_DIR, exosim, read_csv

ONE_LINK = SOURCE_DIR / "examples" / "one_link.yaml"


def without_wall_time(summary: dict) -> dict:
    s = dict(summary)
    s.pop("wall_time")
    s.pop("cpu_time", None)  # a clock, like wall_time
    return s


def test_run_equals_exosim_run(example, tmp_path):
    csv, summary = tmp_path / "out.csv", tmp_path / "summary.json"
    exosim("run", example, "-q", "-o", csv, "--summary", summary)
    columns, rows = read_csv(csv)
    r = exodyn.run(example)
    assert r.ok and r.status == "completed"
    assert r.trajectory.columns == columns
    assert r.trajectory.values.tolist() == rows  # bit for bit
    ref = json.loads(summary.read_text())
    assert without_wall_time(r.summary) == without_wall_time(ref)
    assert r.stats == ref["stats"] and r.t_final == ref["t_final"]
    assert [w.name for w in r.work] == [a["name"] for a in ref["actuators"]]
    assert r.work_in == ref["work_in"] and r.dissipated == ref["dissipated"]


GAIT = sorted((SOURCE_DIR / "examples" / "gait").glob("*.yaml"))


@pytest.mark.parametrize("example", GAIT, ids=[p.stem for p in GAIT])
def test_gait_example_run_equals_exosim_run(example, tmp_path):
    """The gait examples (joints with motors, a chart, external forces from tables) have no
    `simulation` block (they are exosim inverse's): run them 0.3 s with --set as a user would."""
    csv, summary = tmp_path / "out.csv", tmp_path / "summary.json"
    sets = {"simulation.t_end": 0.3, "simulation.dt_out": 0.01}
    args = [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]
    exosim("run", example, "-q", "-o", csv, "--summary", summary, *args)
    columns, rows = read_csv(csv)
    r = exodyn.run(example, overrides=sets)
    assert r.ok and r.status == "completed"
    assert r.trajectory.columns == columns
    assert len(rows) == 31 and r.trajectory.values.tolist() == rows  # bit for bit
    ref = json.loads(summary.read_text())
    assert without_wall_time(r.summary) == without_wall_time(ref)
    assert [w.name for w in r.work] == [a["name"] for a in ref["actuators"]]


def test_run_with_overrides_equals_exosim_set(tmp_path):
    csv = tmp_path / "out.csv"
    sets = {"links[0].mass": 2.5, "simulation.t_end": 0.4, "links[0].initial.phi_rate": 1.5}
    args = []
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    exosim("run", ONE_LINK, "-q", "-o", csv, *args)
    columns, rows = read_csv(csv)
    r = exodyn.run(ONE_LINK, overrides=sets)
    assert r.trajectory.columns == columns and r.trajectory.values.tolist() == rows
    # overrides on a loaded Config stack on its own
    cfg = exodyn.load_config(ONE_LINK, {"links[0].mass": 2.5})
    r2 = exodyn.run(cfg, {"simulation.t_end": 0.4, "links[0].initial.phi_rate": 1.5})
    assert r2.trajectory.values.tolist() == rows


def test_simulate_equals_run():
    # a config without joints, chart or external forces: its model and inputs are all of it
    cfg = exodyn.load_config(ONE_LINK, {"simulation.t_end": 0.5})
    r = exodyn.run(cfg)
    s = exodyn.simulate(cfg.model, cfg.q, cfg.qd, cfg.inputs, cfg.simulation)
    assert s.trajectory.columns == r.trajectory.columns
    assert s.trajectory.values.tolist() == r.trajectory.values.tolist()
    assert without_wall_time(s.summary) == without_wall_time(r.summary)


def test_simulation_spec_runs_as_run(example):
    cfg = exodyn.load_config(example, {"simulation.t_end": 0.3})
    spec = cfg.simulation_spec()
    assert spec.q0.tolist() == cfg.q.tolist()
    r = exodyn.run(cfg)
    (b,) = exodyn.simulate_batch([spec], threads=1)
    assert b.trajectory.columns == r.trajectory.columns
    assert b.trajectory.values.tolist() == r.trajectory.values.tolist()


def test_simulate_a_model_built_in_python():
    model = exodyn.Model([exodyn.Link(name="rod", mass=1.0, inertia=0.02, rest_length=0.5, stiffness=1e4, damping=2.0)])
    q0 = np.array([0.0, -1.0, 0.51])
    qd0 = np.array([2.0, 0.0, 0.0])
    inputs = [exodyn.LinkInputs(axial_force=exodyn.Signal.sine(amplitude=20.0, omega=30.0),
                                torque_psi=exodyn.Signal.sine(amplitude=0.5, omega=2.0))]
    opts = exodyn.SimulationOptions(t_end=0.5, dt_out=0.01)
    r = exodyn.simulate(model, q0, qd0, inputs, opts)
    tr = r.trajectory
    assert tr.rows == 51 and tr["t"][-1] == 0.5
    assert tr.columns[:7] == ["t", "phi_1", "psi_1", "l_1", "dphi_1", "dpsi_1", "dl_1"]
    assert tr.columns[-2:] == ["M_psi_1", "Fa_1"]
    # the energy balance E - E0 = W_in - D holds along the run
    residual = tr["E"] - tr["E"][0] - tr["W_in"] + tr["D"]
    assert np.abs(residual).max() < 1e-5 * (1 + np.abs(tr["E"]).max())
    assert r.max_energy_residual == pytest.approx(np.abs(residual).max(), rel=1e-6, abs=1e-12)
    # the distal end is at length l from O
    np.testing.assert_allclose(np.sqrt(tr["x_1"] ** 2 + tr["y_1"] ** 2 + tr["z_1"] ** 2), tr["l_1"], rtol=1e-12)
    # defaults: no inputs, qd0 = 0 (the rod falls from rest towards psi = -pi/2: a short run)
    free = exodyn.simulate(model, q0, options=exodyn.SimulationOptions(t_end=0.1, dt_out=0.01))
    assert free.trajectory.columns[-1] == "D" and free.trajectory["dphi_1"][0] == 0.0
    # a prescribed length
    pres = [exodyn.LinkInputs(length_mode=exodyn.LengthMode.PRESCRIBED, delta_length=exodyn.Signal.sine(amplitude=0.01, omega=5.0))]
    rp = exodyn.simulate(model, q0, qd0, pres, opts)
    np.testing.assert_allclose(rp.trajectory["l_1"], 0.5 + 0.01 * np.sin(5.0 * rp.trajectory["t"]), rtol=1e-12)
    assert "F_1" in rp.trajectory.columns and "dl_1" in rp.trajectory.columns


def test_trajectory_views_and_conversions():
    r = exodyn.run(ONE_LINK, {"simulation.t_end": 0.1})
    tr = r.trajectory
    assert not tr.values.flags.writeable
    assert np.shares_memory(tr["t"], tr.values)
    assert list(tr) == tr.columns and len(tr) == len(tr.columns)
    s = tr.to_structured()
    assert s.dtype.names == tuple(tr.columns) and s["E"].tolist() == tr["E"].tolist()
    assert set(tr.to_dict()) == set(tr.columns)
    with pytest.raises(KeyError, match="no column 'nope'"):
        tr["nope"]
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pandas"):
            tr.to_pandas()
    else:
        df = tr.to_pandas()
        assert list(df.columns) == tr.columns and df["t"].tolist() == tr["t"].tolist()


def singular_config():
    # a link pushed up through the vertical: psi reaches pi/2, where the chart is singular
    return exodyn.load_config(ONE_LINK, {"links[0].initial.psi": 1.5, "links[0].initial.psi_rate": 3.0,
                                         "links[0].initial.phi_rate": 0.0, "simulation.t_end": 1.0})


def test_failure_raises_with_exosims_message(tmp_path):
    cfg = singular_config()
    with pytest.raises(exodyn.SimulationError) as info:
        exodyn.run(cfg)
    e = info.value
    assert e.result.status == "singular" and e.result.trajectory.rows > 0
    r = exosim("run", ONE_LINK, "-q", "-o", tmp_path / "o.csv", *sum((["--set", s] for s in cfg.overrides), []),
               check=False)
    assert r.returncode == 3
    assert "exosim: " + str(e) == r.stderr.rstrip("\n")
    columns, rows = read_csv(tmp_path / "o.csv")
    assert e.result.trajectory.values.tolist() == rows
    # check=False returns the result
    res = exodyn.run(cfg, check=False)
    assert not res.ok and res.flag_name and res.message == e.result.message


def test_bad_simulation_inputs_raise():
    model = exodyn.Model([exodyn.Link()])
    with pytest.raises(ValueError, match="3n = 3"):
        exodyn.simulate(model, np.zeros(4))
    with pytest.raises(ValueError, match="one LinkInputs per link"):
        exodyn.simulate(model, [0.0, -1.0, 1.0], inputs=[exodyn.LinkInputs(), exodyn.LinkInputs()])
    with pytest.raises(ValueError, match="method must be"):
        exodyn.SimulationOptions(method="rk4")
    bad = exodyn.SimulationOptions(t_end=1.0, dt_out=0.0)
    assert bad.check(6) == "dt_out must be > 0 [s], found 0"
    res = exodyn.simulate(model, [0.0, -1.0, 1.0], options=bad, check=False)
    assert res.status == "failed" and "dt_out must be > 0" in res.message
    with pytest.raises(exodyn.SimulationError, match="dt_out must be > 0"):
        exodyn.simulate(model, [0.0, -1.0, 1.0], options=bad)
    with pytest.raises(TypeError):
        exodyn.simulate(model, [0.0, -1.0, 1.0], inputs=[3.0])


def test_signals():
    s = exodyn.Signal.sine(amplitude=2.0, omega=3.0, offset=1.0, phase=0.5)
    assert s.kind == "sine" and s(0.2) == 1.0 + 2.0 * math.sin(3.0 * 0.2 + 0.5)
    v, rate, acc = s.eval(0.2)
    assert rate == pytest.approx(6.0 * math.cos(1.1)) and acc == pytest.approx(-18.0 * math.sin(1.1))
    assert exodyn.Signal.constant(4.0)(10.0) == 4.0 and exodyn.Signal(4.0)(1.0) == 4.0
    t = exodyn.Table([0.0, 1.0, 2.0], [0.0, 2.0, 0.0], interpolation="linear", periodic=True)
    st = exodyn.Signal.table(t)
    assert st.kind == "table" and st(0.5) == 1.0 and st(2.5) == 1.0
    with pytest.raises(ValueError, match="times must increase strictly"):
        exodyn.Table([0.0, 0.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="periodic table must end on its first value"):
        exodyn.Table([0.0, 1.0], [0.0, 1.0], periodic=True)
    with pytest.raises(ValueError, match="interpolation must be"):
        exodyn.Table([0.0, 1.0], [0.0, 1.0], interpolation="spline")
    pd = exodyn.Torque.pd(0.3, kp=10.0, kd=1.0)
    assert pd.kind == "pd" and pd.value(0.0, 0.1, 0.5) == pytest.approx(10.0 * 0.2 - 0.5)
    li = exodyn.LinkInputs(torque_phi=2.0, axial_force=s)
    assert li.torque_phi.kind == "signal" and li.torque_phi.signal(0.0) == 2.0
    assert li.axial_force.kind == "sine" and li.length_mode == exodyn.LengthMode.ELASTIC


def test_methods_and_rigid_links():
    """The methods by name (erk of order 5 or 8, auto), the RIGID length mode against
    PRESCRIBED with delta = 0 (the same motion, a different solve: docs/simulation.md)."""
    model = exodyn.Model([exodyn.Link(name="a", mass=1.0, inertia=0.02, rest_length=0.5),
                          exodyn.Link(name="b", mass=0.7, inertia=0.01, rest_length=0.4)])
    q0 = np.array([0.0, 0.3, -0.8, -1.1, 0.5, 0.4])
    qd0 = np.array([1.0, -0.5, 0.2, 0.0, 0.0, 0.0])
    for name in ("bdf", "adams", "erk", "auto"):
        assert exodyn.SimulationOptions(method=name).method == name
    o = exodyn.SimulationOptions(method="erk", order=8)
    assert o.order == 8
    with pytest.raises(ValueError, match="'erk' or 'auto', found 'rk4'"):
        exodyn.SimulationOptions(method="rk4")
    with pytest.raises(ValueError, match="order must be 5 or 8, found 6"):
        o.order = 6
    runs = {}
    for mode in ("RIGID", "PRESCRIBED"):
        inputs = [exodyn.LinkInputs(length_mode=getattr(exodyn.LengthMode, mode)) for _ in range(2)]
        for method in ("bdf", "erk"):
            opts = exodyn.SimulationOptions(t_end=0.5, dt_out=0.05, method=method, order=8, rtol=1e-11, atol=1e-12)
            runs[mode, method] = exodyn.simulate(model, q0, qd0, inputs, opts).trajectory
    ref = runs["PRESCRIBED", "bdf"]
    for key, tr in runs.items():
        assert tr.rows == ref.rows == 11, key
        for c in ("phi_1", "psi_1", "phi_2", "psi_2", "F_1", "F_2"):
            np.testing.assert_allclose(tr[c], ref[c], rtol=1e-7, atol=1e-7, err_msg=str((key, c)))
        np.testing.assert_allclose(tr["l_2"], 0.4, rtol=0, atol=1e-15)
    # no stretch, no spring: the rigid links' energy is conserved
    e = runs["RIGID", "erk"]["E"]
    assert np.abs(e - e[0]).max() < 1e-8 * (1 + np.abs(e).max())
