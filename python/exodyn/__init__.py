"""exodyn: equations of motion of spatial rod systems whose links change length.

The C++ library (Model, Data and the algorithms: mass_matrix, bias, forward_dynamics, ...),
its CVODE simulator (simulate, simulate_batch) and exosim's configs (load_config, run),
from Python, with NumPy arrays in and out. See docs/python.md.

    >>> import exodyn
    >>> model = exodyn.Model()
    >>> model.add_link(exodyn.Link(name="thigh", mass=8.0, inertia=0.14, rest_length=0.45))
    0
    >>> data = exodyn.Data(model)
"""

from __future__ import annotations

import json as _json
import math as _math
import numbers as _numbers
import os as _os
import re as _re
from collections.abc import Mapping as _Mapping
from typing import Any, Iterable, NamedTuple, Optional, Sequence, Union

from . import _exodyn
from ._exodyn import (  # noqa: F401  (re-exported)
    BASE,
    Data,
    LengthMode,
    Link,
    LinkInputs,
    Model,
    ModelIssue,
    Signal,
    Simulation,
    SimulationOptions,
    SingularError,
    Table,
    Torque,
    __version__,
    bias,
    com_positions,
    compute_all_terms,
    compute_frames,
    coordinate_names,
    coriolis,
    damping,
    distal_jacobian,
    distal_positions,
    elastic,
    forward_dynamics,
    forward_dynamics_recursive,
    forward_kinematics,
    gravity,
    inverse_dynamics,
    joint_positions,
    kinetic_energy,
    mass_matrix,
    potential_energy,
    state_names,
    validate,
)

__all__ = [
    "BASE", "Config", "ConfigError", "Data", "Diagnostic", "LengthMode", "Link", "LinkInputs",
    "Model", "ModelIssue", "Signal", "Simulation", "SimulationError", "SimulationOptions",
    "SimulationResult", "SingularError", "Table", "Torque", "Trajectory", "ActuatorWork",
    "bias", "com_positions", "compute_all_terms", "compute_frames", "coordinate_names",
    "coriolis", "damping", "distal_jacobian", "distal_positions", "elastic", "evaluate",
    "forward_dynamics", "forward_dynamics_recursive", "forward_kinematics", "gravity",
    "inverse_dynamics", "joint_positions", "kinetic_energy", "load_config", "mass_matrix",
    "potential_energy", "run", "simulate", "simulate_batch", "state_names", "validate",
    "StudyError", "SweepResult", "study_runs", "sweep",
]


# ---- errors ----------------------------------------------------------------------------

class Diagnostic(NamedTuple):
    """One located message of exosim's config loader (docs/config.md, "Errors")."""

    file: str       #: the config's name, a table's file, or "<--set k>" for an override
    line: int       #: 1-based; 0 when unknown
    column: int     #: 1-based; 0 when unknown
    key_path: str   #: e.g. "links[1].mass"; "" when none
    message: str    #: the message alone
    text: str       #: the whole line as exosim prints it: "file:line:col: key.path: message"

    def __str__(self) -> str:
        return self.text


class ConfigError(ValueError):
    """A config that exosim would refuse: every located message, as exosim prints them.

    ``file``, ``line``, ``column``, ``key_path`` and ``message`` are those of the first
    message; ``diagnostics`` holds them all (a list of Diagnostic).
    """

    def __init__(self, diagnostics: Sequence[Diagnostic]):
        self.diagnostics = list(diagnostics)
        first = self.diagnostics[0] if self.diagnostics else Diagnostic("", 0, 0, "", "invalid config", "invalid config")
        self.file, self.line, self.column = first.file, first.line, first.column
        self.key_path, self.message = first.key_path, first.message
        super().__init__("\n".join(d.text for d in self.diagnostics))


class SimulationError(RuntimeError):
    """A simulation that did not complete (a solver failure, a coordinate singularity).

    The text is exosim's ("simulation failed at t = 0.5 s: ..."); ``result`` is the
    SimulationResult with the rows up to the failure.
    """

    def __init__(self, result: "SimulationResult"):
        self.result = result
        super().__init__(f"simulation failed at t = {_number(result.t_final)} s: {result.message}")


def _number(v: float) -> str:
    return repr(float(v)) if _math.isfinite(v) else str(v)


def _diagnostics(items) -> list:
    return [Diagnostic(*d) for d in items]


# ---- configs ---------------------------------------------------------------------------

PathOrText = Union[str, "_os.PathLike[str]"]


def _override_value(v: Any) -> str:
    """A Python value as the text of a --set value (YAML)."""
    if isinstance(v, str):
        return v
    if v is None:
        return "null"
    if isinstance(v, bool) or type(v).__name__ == "bool_":
        return "true" if v else "false"
    if isinstance(v, _Mapping):
        return "{" + ", ".join(f"{k}: {_override_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)) or getattr(v, "ndim", 0) > 0:
        return "[" + ", ".join(_override_value(x) for x in v) + "]"
    if isinstance(v, _numbers.Integral):
        return str(int(v))
    if isinstance(v, _numbers.Real):
        f = float(v)
        if _math.isnan(f):
            return ".nan"
        if _math.isinf(f):
            return ".inf" if f > 0 else "-.inf"
        return repr(f)
    raise TypeError(f"override value {v!r}: expected a number, bool, str, list or dict")


def _override_args(overrides) -> list:
    """A dict {"links[0].mass": 2.5} or a list of "key.path=value" strings: exosim's --set."""
    if overrides is None:
        return []
    if isinstance(overrides, _Mapping):
        out = []
        for k, v in overrides.items():
            if not isinstance(k, str):
                raise TypeError(f"override key {k!r}: expected a key path such as 'links[0].mass'")
            out.append(f"{k}={_override_value(v)}")
        return out
    if isinstance(overrides, str):
        raise TypeError("overrides: expected a dict {'key.path': value} or a list of 'key.path=value' strings")
    out = list(overrides)
    for o in out:
        if not isinstance(o, str):
            raise TypeError(f"override {o!r}: expected a 'key.path=value' string")
    return out


def _looks_like_yaml(s: str) -> bool:
    return "\n" in s or s.lstrip().startswith(("{", "#", "---")) or ": " in s


class Config:
    """A config loaded by exosim's own loader (docs/config.md): the model, the initial state,
    the inputs and the simulation options. Made by load_config()."""

    __slots__ = ("_c",)

    def __init__(self, raw):
        self._c = raw

    model = property(lambda self: self._c.model, doc="the Model (a copy)")
    names = property(lambda self: self._c.names, doc="link names, in list order")
    q = property(lambda self: self._c.q, doc="initial coordinates (3n, block order)")
    qd = property(lambda self: self._c.qd, doc="initial rates (3n)")
    Q = property(lambda self: self._c.Q, doc="the generalized forces at t = 0 (3n)")
    inputs = property(lambda self: self._c.inputs, doc="one LinkInputs per link")
    simulation = property(lambda self: self._c.simulation, doc="the simulation block (SimulationOptions)")
    has_t_end = property(lambda self: self._c.has_t_end, doc="simulation.t_end is given (run needs it)")
    angles_in_degrees = property(lambda self: self._c.angles_in_degrees)
    coordinate_names = property(lambda self: self._c.coordinate_names)
    state_names = property(lambda self: self._c.state_names)
    source = property(lambda self: self._c.source, doc="the file name as given, or '<string>'")
    text = property(lambda self: self._c.text, doc="the YAML text it was loaded from")
    overrides = property(lambda self: list(self._c.overrides), doc="the --set overrides applied")

    @property
    def nlinks(self) -> int:
        return len(self._c.names)

    def effective_yaml(self) -> str:
        """The effective config as YAML, every default filled in (exosim --print-config)."""
        return self._c.effective_yaml()

    def simulation_spec(self) -> Simulation:
        """This config as a Simulation (for simulate_batch): it runs as run(config) does, with
        the config's joints, chart and external forces."""
        return self._c.simulation_spec()

    def __repr__(self) -> str:
        return f"<exodyn.Config {self.source!r}: {self.nlinks} links>"


def load_config(source: PathOrText, overrides=None, *, base_dir: Optional[str] = None) -> Config:
    """Loads an exosim config with exosim's loader: a file name (str or os.PathLike) or the
    YAML text itself (a str with a newline, or one that is not an existing file and reads as
    YAML: "{...}", "key: value").

    ``overrides``: a dict {"links[0].mass": 2.5} or a list of "key.path=value" strings,
    applied as exosim's --set. Relative table files are read from ``base_dir`` (default: the
    config file's directory, or the current directory for text).

    Raises ConfigError (a ValueError) with every located message, FileNotFoundError/OSError
    with exosim's message when the file cannot be read, TypeError for a wrong argument type.
    """
    sets = _override_args(overrides)
    if isinstance(source, _os.PathLike):
        source = _os.fspath(source)
    if not isinstance(source, str):
        raise TypeError(f"load_config: expected a file name or YAML text, found {type(source).__name__}")
    if not _os.path.exists(source) and _looks_like_yaml(source):
        text, name = source, "<string>"
    else:
        ok, text = _exodyn._read_text_file(source)
        if not ok:
            raise (FileNotFoundError if not _os.path.exists(source) else OSError)(text)
        name = source
    raw, diags = _exodyn._load_config(text, name, base_dir or "", sets)
    if raw is None:
        raise ConfigError(_diagnostics(diags))
    return Config(raw)


def _as_config(config, overrides=None) -> Config:
    if isinstance(config, Config):
        if overrides:
            c = config._c
            raw, diags = _exodyn._load_config(c.text, c.source, c.base_dir, list(c.overrides) + _override_args(overrides))
            if raw is None:
                raise ConfigError(_diagnostics(diags))
            return Config(raw)
        return config
    return load_config(config, overrides)


_LOCATED = _re.compile(r"^(\d+):(\d+): (.*)$")


def _run_settings_error(config: Config) -> Optional[ConfigError]:
    text = _exodyn._check_run_settings(config._c)
    if not text:
        return None
    diags = []
    for line in text.splitlines():
        rest, line_no, col = line, 0, 0
        if line.startswith(config.source + ":"):
            rest = line[len(config.source) + 1:]
            m = _LOCATED.match(rest)
            if m:
                line_no, col, rest = int(m.group(1)), int(m.group(2)), m.group(3)
        key_path, _, message = rest.partition(": ")
        diags.append(Diagnostic(config.source, line_no, col, key_path, message, line))
    return ConfigError(diags)


def evaluate(config, overrides=None, *, mass_matrix: bool = False) -> dict:
    """exosim eval: the terms of M q'' + h = Q at the config's initial state, as the dict of
    exosim eval's JSON ("M", "coriolis", "gravity", ..., "qdd"); M above 100 links only with
    mass_matrix=True. Raises ConfigError, or SingularError when the state admits no answer."""
    cfg = _as_config(config, overrides)
    text, diags = _exodyn._evaluate(cfg._c, mass_matrix)
    if not text:
        raise SingularError("\n".join(Diagnostic(*d).text for d in diags))
    return _json.loads(text)


# ---- results -----------------------------------------------------------------------------

class ActuatorWork(NamedTuple):
    name: str
    positive: float  #: work done [J]
    negative: float  #: work absorbed [J] (what recuperation could recover), <= 0


class Trajectory(_Mapping):
    """The samples of a run, with exosim's CSV columns (docs/config.md, "The columns"):
    t, phi_i.., psi_i.., l_i.., dphi_i.., x_i, y_i, z_i, T, V, E, W_in, D, the actuators.

    A mapping from column name to a 1-D NumPy array (a view, no copy); ``values`` is the
    whole rows x columns array, ``columns`` the names in order.
    """

    __slots__ = ("_raw", "columns", "values", "_index")

    def __init__(self, raw):
        self._raw = raw  # owns the memory of `values`
        self.columns = list(raw.columns)
        self.values = raw.values
        self._index = {c: k for k, c in enumerate(self.columns)}

    def __getitem__(self, name: str):
        try:
            return self.values[:, self._index[name]]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}") from None

    def __iter__(self):
        return iter(self.columns)

    def __len__(self) -> int:
        return len(self.columns)

    @property
    def rows(self) -> int:
        return self.values.shape[0]

    def to_dict(self) -> dict:
        """{column: 1-D array} (views)."""
        return {c: self[c] for c in self.columns}

    def to_structured(self):
        """A NumPy structured array (a copy), one float64 field per column."""
        import numpy as np

        out = np.empty(self.rows, dtype=[(c, np.float64) for c in self.columns])
        for k, c in enumerate(self.columns):
            out[c] = self.values[:, k]
        return out

    def to_pandas(self):
        """A pandas DataFrame of the columns (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Trajectory.to_pandas needs pandas (pip install pandas)") from e
        return pd.DataFrame(self.values, columns=self.columns, copy=True)

    def __repr__(self) -> str:
        return f"<exodyn.Trajectory: {self.rows} rows x {len(self.columns)} columns>"


class SimulationResult:
    """A run's trajectory and summary: status ("completed", "singular", "failed", "stopped"),
    message, flag_name, t_final, CVODE statistics, the energy balance, each actuator's work.
    ``summary`` is the dict of exosim run --summary's JSON."""

    __slots__ = ("trajectory", "summary", "status", "message", "flag_name", "t_final", "stats",
                 "work", "work_in", "dissipated", "max_energy_residual", "wall_time")

    def __init__(self, raw):
        self.trajectory = Trajectory(raw)
        self.summary = _json.loads(raw.summary_json)
        self.status = raw.status
        self.message = raw.message
        self.flag_name = raw.flag_name
        self.t_final = raw.t_final
        self.stats = raw.stats
        self.work = [ActuatorWork(*w) for w in raw.work]
        self.work_in = raw.work_in
        self.dissipated = raw.dissipated
        self.max_energy_residual = raw.max_energy_residual
        self.wall_time = raw.wall_time

    @property
    def ok(self) -> bool:
        return self.status == "completed"

    def __repr__(self) -> str:
        return (f"<exodyn.SimulationResult {self.status} at t = {_number(self.t_final)} s, "
                f"{self.trajectory.rows} rows>")


def _result(raw, check: bool) -> SimulationResult:
    r = SimulationResult(raw)
    if check and not r.ok:
        raise SimulationError(r)
    return r


# ---- running -----------------------------------------------------------------------------

def simulate(model: Model, q0, qd0=None, inputs: Optional[Sequence[LinkInputs]] = None,
             options: Optional[SimulationOptions] = None, *, check: bool = True) -> SimulationResult:
    """Integrates the model from (q0, qd0) (qd0 default zero) under ``inputs`` (one
    LinkInputs per link; default none) with CVODE, the GIL released. Returns the
    SimulationResult; if the run does not complete, raises SimulationError (with the partial
    result) unless check=False. ValueError for wrong sizes or options."""
    spec = Simulation(model, q0, qd0, None if inputs is None else list(inputs), options)
    return _result(_exodyn._simulate(spec), check)


def run(config, overrides=None, *, check: bool = True) -> SimulationResult:
    """exosim run, from Python: ``config`` a Config, a file name or YAML text; ``overrides`` as
    exosim run --set ({"links[0].mass": 2.5}). Same loader, same simulator, same columns and
    numbers as exosim. Raises ConfigError for a bad config (or no simulation.t_end), and
    SimulationError when the run does not complete (unless check=False)."""
    cfg = _as_config(config, overrides)
    err = _run_settings_error(cfg)
    if err is not None:
        raise err
    return _result(_exodyn._run_config(cfg._c), check)


def simulate_batch(items: Iterable[Union[Config, Simulation, str]], threads: Optional[int] = None,
                   *, check: bool = True) -> list:
    """Runs many simulations on a C++ thread pool (``threads``, default: the number of CPUs),
    the GIL released; results in input order, each identical to running it alone. Items:
    Config, Simulation (e.g. exodyn.Simulation(model, q0, qd0, inputs, options)), or a file
    name / YAML text loaded as a config. With check=True (default) a run that does not
    complete raises SimulationError naming its index."""
    raw_items = []
    for k, it in enumerate(items):
        if isinstance(it, Config):
            err = _run_settings_error(it)
            if err is not None:
                raise err
            raw_items.append(it._c)
        elif isinstance(it, Simulation):
            raw_items.append(it)
        elif isinstance(it, (str, _os.PathLike)):
            cfg = load_config(it)
            err = _run_settings_error(cfg)
            if err is not None:
                raise err
            raw_items.append(cfg._c)
        else:
            raise TypeError(f"simulate_batch: item {k}: expected a Config, a Simulation or a config file, "
                            f"found {type(it).__name__}")
    if threads is None:
        threads = _os.cpu_count() or 1
    if not isinstance(threads, int) or isinstance(threads, bool) or threads < 1:
        raise ValueError(f"threads must be a positive int, found {threads!r}")
    results = [SimulationResult(r) for r in _exodyn._simulate_batch(raw_items, threads)]
    if check:
        for k, r in enumerate(results):
            if not r.ok:
                e = SimulationError(r)
                e.args = (f"item {k}: {e.args[0]}",)
                e.index = k
                raise e
    return results


# ---- design studies (docs/sweep.md) ----------------------------------------------------------

from ._sweep import StudyError, SweepResult, study_runs, sweep  # noqa: E402
