"""railflex: high-frequency vehicle-track coupled dynamics with flexible wheelsets.

The Python face of the railflex library (docs/library.md). Everything runs the same C++ code as
the ``railflex`` command line and gives the same numbers, as NumPy arrays::

    import railflex
    case = railflex.load_case("cases/paper/sleeper-300-model1.toml", set={"run.t_end": 0.3})
    result = railflex.run(case)                      # releases the GIL; Ctrl-C stops it
    f = result.channels["w1l_normal_force"]          # N, sampled at result.t
    result.summary["channels"]["w1l_normal_force"]["max"]

Errors raise ``railflex.InputError`` (a ValueError: bad case, key or option, with the CLI's
message), ``railflex.ModelError`` and ``railflex.SolverError`` (RuntimeErrors).
"""

import json as _json
import math as _math
import os as _os
import warnings as _warnings
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

import numpy as _np

from . import _core
from ._core import InputError, ModelError, SolverError

__version__ = _core.__version__
__all__ = ["load_case", "run", "modes", "contact", "receptance", "schema", "Case", "Result",
           "Modes", "ContactSweep", "Receptance", "InputError", "ModelError", "SolverError"]

Case = _core.Case


def _toml_value(value) -> str:
    """A Python value as the TOML text of a ``--set key=value`` override."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if _math.isnan(value):
            return "nan"
        if _math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return _json.dumps(value)  # a TOML basic string: JSON's escapes are TOML's
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, _os.PathLike):
        return _json.dumps(_os.fspath(value))
    raise TypeError(f"cannot write {type(value).__name__} {value!r} as a case value")


def _overrides(set) -> List[str]:
    """``set`` as ``key=value`` strings: a dict {key: value} or an iterable of "key=value"."""
    if set is None:
        return []
    if isinstance(set, dict):
        return [f"{k}={_toml_value(v)}" for k, v in set.items()]
    if isinstance(set, str):
        return [set]
    return [str(s) for s in set]


def load_case(path, set=None) -> Case:
    """Loads and checks a run case, as ``railflex run PATH --set key=value ...``.

    ``set``: overrides, {key: value} (e.g. {"run.t_end": 0.3, "track.kind": "rigid",
    "wheelset.modes": [1, 2]}) or ["key=value", ...]. The case's ``resolved()`` is the
    self-contained TOML that a run writes as case.resolved.toml.
    """
    return _core.load_case(_os.fspath(path), _overrides(set))


@dataclass
class Result:
    """A run: ``t`` (s) and ``channels`` (name -> array over t) without a CSV round trip;
    ``units`` (name -> unit), ``summary`` (summary.json as a dict), ``out`` (the output directory
    or None), ``data`` (the samples as one array, column 0 = t, then the channels in order)."""

    t: _np.ndarray
    channels: Dict[str, _np.ndarray]
    units: Dict[str, str]
    summary: Dict[str, Any]
    out: Optional[str]
    data: _np.ndarray

    def __repr__(self) -> str:
        span = f"t = {self.t[0]:.6g} .. {self.t[-1]:.6g} s" if len(self.t) else "no samples"
        return (f"Result({len(self.channels)} channels, {len(self.t)} samples, {span}, "
                f"out={self.out!r})")

    def to_pandas(self):
        """The channels as a pandas DataFrame indexed by t (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self.channels, index=pd.Index(self.t, name="t"))


def _result(raw) -> Result:
    data = raw["data"]
    names = raw["channels"]
    return Result(t=data[:, 0], channels={n: data[:, i + 1] for i, n in enumerate(names)},
                  units=dict(zip(names, raw["units"])), summary=_json.loads(raw["summary"]),
                  out=None if raw["out"] is None else str(raw["out"]), data=data)


def run(case, t_end: Optional[float] = None, solver: Optional[str] = None,
        out=None, progress: bool = False) -> Result:
    """Runs a case (a Case or a path) as ``railflex run`` does.

    ``t_end`` replaces run.t_end (like --t-end), ``solver`` sets solver.name (like --solver);
    either reloads the case file with the case's overrides, as the CLI reads it.
    With ``out`` the run writes the CLI's files there (timeseries.csv, summary.json,
    case.resolved.toml; on a failure timeseries.csv.partial and failure.json); without it,
    nothing is left on disk. The GIL is released during the run; Ctrl-C stops it at the next
    step (KeyboardInterrupt; with ``out``, failure.json says "status": "interrupted").
    A solver failure raises SolverError, with the partial result as its ``result``.
    """
    if not isinstance(case, Case):
        case = load_case(case)
    raw = _core.run(case, t_end, solver, None if out is None else _os.fspath(out), progress)
    result = _result(raw)
    if not raw["ok"]:
        err = SolverError(raw["failure"])
        err.result = result
        raise err
    dropped = result.summary.get("model", {}).get("contact", {}).get("dropped_loaded_contacts", 0)
    if dropped:
        _warnings.warn(f"{dropped} loaded contact point(s) were dropped for a closer candidate "
                       "(more than 3 simultaneous points on a wheel; docs/coupled-model.md)")
    return result


@dataclass
class Modes:
    """Free-free modes of a wheelset (``railflex modes``), one entry per mode, ascending
    frequency. rim_left/right: (n, 6) rigid motion of the rim section at the contact
    [u_x, u_y, u_z (m), theta_x, theta_y, theta_z (rad)] per unit modal coordinate;
    bearing_left/right: (n, 3) axle-box translations (m)."""

    name: str
    frequency_hz: _np.ndarray
    damping_ratio: _np.ndarray
    modal_mass: _np.ndarray
    harmonic: _np.ndarray
    kind: List[str]
    plane: List[str]
    rim_left: _np.ndarray
    rim_right: _np.ndarray
    bearing_left: _np.ndarray
    bearing_right: _np.ndarray
    rim_fit_residual: _np.ndarray
    mass: float
    attachment_mass: float
    inertia: _np.ndarray
    centre_of_mass: _np.ndarray
    fmax_hz: float
    solve_seconds: float
    _handle: Any = field(repr=False)

    def modal_json(self) -> str:
        """The modal JSON file's text (docs/flexible-wheelset.md), as ``railflex modes --out``."""
        return self._handle.modal_json()

    def write(self, path) -> None:
        """Writes the modal JSON file, usable as a case's wheelset.modal_file."""
        self._handle.write(_os.fspath(path))


def modes(wheelset_file, fmax: float = 0.0, harmonics=None, set=None) -> Modes:
    """Free-free modes of a wheelset file up to ``fmax`` Hz (0: the file's modes.fmax_hz), as
    ``railflex modes --wheelset FILE --fmax FMAX``."""
    path = _os.fspath(wheelset_file)
    h = _core.modes(path, _overrides(set), float(fmax), list(harmonics or []),
                    f"railflex modes --wheelset {path} (axisymmetric-harmonic FE)")
    return Modes(**h.as_dict(), _handle=h)


@dataclass
class ContactSweep:
    """Quasi-static contact of a rigid wheelset over lateral shifts (``railflex contact``).
    ``table``: one row per shift, ``columns`` as the CLI's CSV; ``data[column]`` its column."""

    wheel: str
    rail: str
    geometry: Dict[str, float]
    columns: List[str]
    table: _np.ndarray = field(repr=False)
    dr_min: float
    dr_max: float
    conicity: Optional[Dict[str, float]]
    conicity_error: str
    flange_contact_y: float
    rows_with_two_contacts: int
    jumps_left: List[float]
    jumps_right: List[float]

    @property
    def data(self) -> Dict[str, _np.ndarray]:
        return {c: self.table[:, i] for i, c in enumerate(self.columns)}


def contact(wheel: str = "S1002", rail: str = "60E1", preset: Optional[str] = None,
            gauge: Optional[float] = None, inclination: Optional[float] = None,
            flange_back: Optional[float] = None, tape_offset: Optional[float] = None,
            r0: Optional[float] = None, rail_file_inclination: Optional[float] = None,
            gap_tol: float = 1e-5, y_from: float = -0.010, y_to: float = 0.010,
            y_step: float = 0.0005, yaw_per_y: float = 0.0,
            amplitude: float = 0.003) -> ContactSweep:
    """Wheel-rail contact geometry over lateral shifts y_from..y_to (m), as ``railflex contact``
    with the same options (preset: "european", "crh" or a geometry file)."""
    d = _core.contact(wheel, rail, preset or "", gauge, inclination, flange_back, tape_offset, r0,
                      rail_file_inclination, gap_tol, y_from, y_to, y_step, yaw_per_y, amplitude)
    return ContactSweep(**d)


@dataclass
class Receptance:
    """Point receptance of a track (``railflex receptance``): ``alpha`` (m/N, complex) at
    ``f`` (Hz); ``magnitude`` and ``phase`` (rad) are the CLI's CSV columns."""

    track: str
    x: float
    dofs: int
    f: _np.ndarray
    alpha: _np.ndarray

    @property
    def magnitude(self) -> _np.ndarray:
        return _np.abs(self.alpha)

    @property
    def phase(self) -> _np.ndarray:
        return _np.angle(self.alpha)


def receptance(track_file, at: str = "midspan", dir: str = "vertical", rail: str = "left",
               f_from: float = 10.0, f_to: float = 3000.0, f_step: float = 2.0,
               set=None) -> Receptance:
    """Point receptance of a track file, as ``railflex receptance --track FILE ...``."""
    d = _core.receptance(_os.fspath(track_file), _overrides(set), at, dir, rail, f_from, f_to,
                         f_step)
    return Receptance(**d)


def schema(kind: str = "case") -> Dict[str, Any]:
    """The JSON Schema of case files (or of a part file: vehicle, irregularity, track, rail,
    wheelset), as ``railflex schema --kind KIND``."""
    return _json.loads(_core.schema(kind))
