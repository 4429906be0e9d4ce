"""ahcsim from Python: load and edit scenes, run them, get numpy arrays.

The simulator itself is the Rust crate (the ``ahcsim`` command runs the same code);
this package calls it in process, with the GIL released while Rust runs.

>>> import ahcsim
>>> r = ahcsim.run("scenes/paper/table2-level3-rigid.toml")
>>> r.series["rope_tension_n"].max()          # doctest: +SKIP
>>> r.summary["analysis"]                      # summary.json as a dict

Conventions: SI units, the unit in each column's name (``rope_tension_n`` in N,
``time_s`` in s) and in :attr:`Result.units`; columns and summary are exactly
those of ``ahcsim run``'s ``timeseries.csv`` and ``summary.json`` (the same bits).
See docs/python.md.
"""

from __future__ import annotations

import copy
import json
import os
import tomllib
from pathlib import Path
from typing import Any, Iterable, Iterator, Mapping

import numpy as np

from . import _ahcsim

__version__ = _ahcsim.__version__

__all__ = [
    "Scene",
    "SceneError",
    "SimulationError",
    "Result",
    "Stream",
    "Simulation",
    "run",
    "run_many",
    "stream",
    "check",
]


class SceneError(ValueError):
    """Bad scene input: what ``ahcsim check`` reports (exit code 2 on the command line).

    ``field`` is the dotted path of the field (``rope.length_m``), ``file`` the scene
    file (or ``<dict>`` under the working folder for a scene built from a dict),
    ``problem`` what is wrong, ``line``/``column`` where in the file (None for a scene
    changed since it was read); these are the first error's. ``errors`` holds every
    error found, one SceneError each, in file order (the command's lines).
    """

    def __init__(self, errors: list[dict[str, Any]]):
        first = errors[0]
        self.field: str = first["field"]
        self.file: str = first["file"]
        self.problem: str = first["problem"]
        self.line: int | None = first.get("line")
        self.column: int | None = first.get("column")
        super().__init__("\n".join(e["message"] for e in errors))
        self.errors: list[SceneError] = (
            [self] if len(errors) == 1 else [SceneError([e]) for e in errors]
        )


class SimulationError(RuntimeError):
    """A run that stopped early (numerically unstable, a model limit): the message
    says where and why; ``result`` holds what it ran (``summary["status"]`` is
    ``"incomplete"``), as ``ahcsim run`` keeps a partial run folder (exit code 3)."""

    def __init__(self, message: str, result: "Result", exit_code: int):
        super().__init__(message)
        self.result = result
        self.exit_code = exit_code


def _columns(raw: list[bytearray]) -> list[np.ndarray]:
    return [np.frombuffer(b, dtype=np.float64) for b in raw]


class Result:
    """A finished run.

    ``series``: column name → numpy float64 array, the columns of timeseries.csv in
    their order; ``columns``/``units``: names and units in that order; ``summary``:
    summary.json as a dict; ``events``: the run's events (slack, re-tension, DNV
    criterion, sheave escapes, the error that stopped it) as dicts with ``time_s``,
    ``level`` and ``text``.
    """

    def __init__(self, raw: dict[str, Any], series: dict[str, np.ndarray] | None = None):
        self.columns: list[str] = list(raw["columns"])
        self.units: dict[str, str] = dict(zip(raw["columns"], raw["units"]))
        if series is None:
            series = dict(zip(self.columns, _columns(raw["data"])))
        self.series: dict[str, np.ndarray] = series
        self.summary: dict[str, Any] = json.loads(raw["summary_json"])
        self.events: list[dict[str, Any]] = list(raw["events"])
        self._summary_json: str = raw["summary_json"]

    @property
    def complete(self) -> bool:
        """Whether the run went to its end (``summary["status"]`` is not "incomplete")."""
        return self.summary["status"] != "incomplete"

    def summary_json(self) -> str:
        """summary.json's text, as ``ahcsim run`` writes it."""
        return self._summary_json + "\n"

    def to_dataframe(self):
        """The series as a pandas DataFrame (one column per series, in order).

        Needs pandas (``pip install pandas``); the units are in ``df.attrs["units"]``.
        """
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError(
                "Result.to_dataframe needs pandas: pip install pandas "
                "(Result.series has the same columns as numpy arrays)"
            ) from e
        df = pd.DataFrame({c: self.series[c] for c in self.columns})
        df.attrs["units"] = dict(self.units)
        return df

    def __repr__(self) -> str:
        n = len(self.series[self.columns[0]]) if self.columns else 0
        return (
            f"<ahcsim.Result {self.summary['scene_name']!r}: {n} rows, "
            f"{len(self.columns)} columns, {self.summary['status']}>"
        )


_DICT_FILE = "<dict>"


class Scene:
    """A scene: the content of a scene TOML file as a nested dict, with the file it
    came from (which names it in errors and is the base of its relative paths, such
    as ``sea.record``).

    ``Scene.load(path)``, ``Scene.from_dict(d)``, ``scene.to_dict()``;
    ``scene["rope.length_m"] = 2000.0`` or ``scene.set("rope.length_m", 2000.0)``;
    ``scene.validate()`` raises :class:`SceneError` as ``ahcsim check`` would.
    """

    def __init__(self, data: Mapping[str, Any], path: str | os.PathLike[str] | None = None):
        self._data: dict[str, Any] = copy.deepcopy(dict(data))
        self.path: Path = Path(path) if path is not None else Path.cwd() / _DICT_FILE
        # The file's own text while the scene is unchanged: errors then carry its
        # lines, and the run reads exactly what the command line would.
        self._text: str | None = None

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> "Scene":
        """Reads a scene file (TOML). Syntax errors raise :class:`SceneError`; call
        :meth:`validate` for the full check."""
        p = Path(path)
        try:
            text = p.read_bytes().decode("utf-8")
            data = tomllib.loads(text)
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
            # The command's own reading, for its message.
            errors = _ahcsim.check_path(str(p))
            if errors:
                raise SceneError(errors) from None
            raise
        s = cls(data, p)
        s._text = text
        return s

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], base_dir: str | os.PathLike[str] | None = None) -> "Scene":
        """A scene from a dict shaped as the TOML file (sections as nested dicts).
        Relative paths in it are taken from ``base_dir`` (default: the working folder)."""
        base = Path(base_dir) if base_dir is not None else Path.cwd()
        return cls(data, base / _DICT_FILE)

    def to_dict(self) -> dict[str, Any]:
        """A deep copy of the scene as a dict (``Scene.from_dict(s.to_dict())`` is ``s``)."""
        return copy.deepcopy(self._data)

    def copy(self) -> "Scene":
        """An independent copy (same file, same content)."""
        s = Scene(self._data, self.path)
        s._text = self._text
        return s

    @staticmethod
    def _split(path: str) -> list[str | int]:
        if not path:
            raise KeyError("empty field path")
        return [int(k) if k.isdigit() else k for k in path.split(".")]

    def get(self, path: str, default: Any = None) -> Any:
        """The value at a dotted path (``"rope.length_m"``), or ``default``."""
        try:
            return self[path]
        except (KeyError, IndexError, TypeError):
            return default

    def __getitem__(self, path: str) -> Any:
        node: Any = self._data
        for k in self._split(path):
            node = node[k]
        return copy.deepcopy(node)

    def set(self, path: str, value: Any) -> "Scene":
        """Sets the value at a dotted path, making the sections on the way; returns
        the scene (for chaining). Not checked until :meth:`validate` or a run."""
        keys = self._split(path)
        node: Any = self._data
        for k in keys[:-1]:
            if isinstance(node, dict):
                node = node.setdefault(k, {})
            else:
                node = node[k]
        node[keys[-1]] = copy.deepcopy(value)
        self._text = None
        return self

    __setitem__ = set

    def __delitem__(self, path: str) -> None:
        keys = self._split(path)
        node: Any = self._data
        for k in keys[:-1]:
            node = node[k]
        del node[keys[-1]]
        self._text = None

    def to_toml(self) -> str:
        """The scene as TOML text (the file's own text while unchanged)."""
        if self._text is not None:
            return self._text
        try:
            return _ahcsim.json_to_toml(json.dumps(self._data, allow_nan=True))
        except ValueError as e:
            raise SceneError(
                [{"file": str(self.path), "field": "(scene)", "problem": str(e),
                  "message": f"{self.path}: the scene has no TOML form: {e}"}]
            ) from None

    def validate(self) -> "Scene":
        """Checks the scene as ``ahcsim check`` does (fields, statics, geometry, the
        records it reads); raises :class:`SceneError` with every problem found."""
        errors = _ahcsim.check(self.to_toml(), str(self.path))
        if errors:
            raise SceneError(_without_lines(errors, str(self.path)) if self._text is None else errors)
        return self

    def __repr__(self) -> str:
        return f"<ahcsim.Scene {self._data.get('name', '?')!r} ({self.path})>"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scene) and self._data == other._data and self.path == other.path


def _changed(sc: "Scene") -> str | None:
    return str(sc.path) if sc._text is None else None


def _without_lines(errors: list[dict[str, Any]], scene_file: str) -> list[dict[str, Any]]:
    # Lines of the scene's generated text would point nowhere the user can see; an
    # error in another file (an RAO table, a record) keeps its line.
    out = []
    for e in errors:
        if os.path.abspath(e["file"]) == os.path.abspath(scene_file):
            e = dict(e, line=None, column=None)
            e["message"] = f"{e['file']}: field `{e['field']}`: {e['problem']}"
        out.append(e)
    return out


SceneLike = Scene | str | os.PathLike | Mapping[str, Any]


def _scene(s: SceneLike) -> Scene:
    if isinstance(s, Scene):
        return s
    if isinstance(s, Mapping):
        return Scene.from_dict(s)
    if isinstance(s, (str, os.PathLike)):
        return Scene.load(s)
    raise TypeError(f"a scene is an ahcsim.Scene, a path or a dict, not {type(s).__name__}")


def _args(s: SceneLike) -> tuple[str, str]:
    sc = _scene(s)
    return sc.to_toml(), str(sc.path)


def _finish(raw: dict[str, Any], changed: str | None, series: dict[str, np.ndarray] | None = None) -> Result:
    # changed: the scene file's path when the scene was changed since it was read.
    if "input_errors" in raw:
        errs = raw["input_errors"]
        raise SceneError(_without_lines(errs, changed) if changed else errs)
    if "error" in raw:
        raise OSError(raw["error"])
    result = Result(raw, series)
    if raw["failure"] is not None:
        f = raw["failure"]
        raise SimulationError(f["message"], result, f["exit_code"])
    return result


def check(scene: SceneLike) -> Scene:
    """The scene, validated (see :meth:`Scene.validate`)."""
    return _scene(scene).validate()


def run(scene: SceneLike) -> Result:
    """Runs a scene (an :class:`Scene`, a path to a scene file, or a dict) in
    memory, as ``ahcsim run`` would, writing no file.

    Raises :class:`SceneError` on bad input and :class:`SimulationError` (with the
    partial result) when the run stops early.
    """
    sc = _scene(scene)
    return _finish(_ahcsim.run(sc.to_toml(), str(sc.path)), _changed(sc))


def run_many(scenes: Iterable[SceneLike], workers: int | None = None) -> list[Result | Exception]:
    """Runs scenes in parallel (``workers`` threads, default one per core), the GIL
    released; returns their results in input order. A scene that fails gives its
    exception (:class:`SceneError`, :class:`SimulationError`) in its place rather
    than stopping the others."""
    scs = [_scene(s) for s in scenes]
    raws = _ahcsim.run_many([(s.to_toml(), str(s.path)) for s in scs], workers)
    out: list[Result | Exception] = []
    for s, raw in zip(scs, raws):
        try:
            out.append(_finish(raw, _changed(s)))
        except (SceneError, SimulationError, OSError) as e:
            out.append(e)
    return out


class Stream:
    """A run read in chunks of rows: iterate it for dicts (column name → numpy
    array of at most ``chunk_rows`` rows); after the last one, :attr:`result` holds
    the summary and events (its ``series`` empty). The run goes on a thread of its
    own, at most two chunks ahead of the reader, so memory stays flat."""

    def __init__(self, scene: SceneLike, chunk_rows: int = 10_000):
        sc = _scene(scene)
        self._changed = _changed(sc)
        self._it = _ahcsim.Stream(sc.to_toml(), str(sc.path), int(chunk_rows))
        self.result: Result | None = None
        self.columns: list[str] = list(self._it.columns)

    def __iter__(self) -> Iterator[dict[str, np.ndarray]]:
        return self

    def __next__(self) -> dict[str, np.ndarray]:
        if self.result is not None:
            raise StopIteration
        item = next(self._it)
        if item is None:
            raise StopIteration
        if isinstance(item, dict):
            empty = {c: np.empty(0) for c in item.get("columns", [])}
            self.result = _finish(item, self._changed, empty)
            raise StopIteration
        return dict(zip(self.columns, _columns(item)))


def stream(scene: SceneLike, chunk_rows: int = 10_000) -> Stream:
    """Runs a scene, its rows in chunks (see :class:`Stream`)."""
    return Stream(scene, chunk_rows)


class Simulation:
    """A run stepped from Python: ``advance_to(t)`` steps it to the step nearest
    ``t`` (s), ``state()`` is the row ``timeseries.csv`` would have now (column →
    float), ``time`` the simulated time (s). The steps and rows are the run's:
    stepping to each output instant gives :func:`run`'s series, bit for bit.
    Stepping holds the GIL (the rapier world does not move between threads).
    """

    def __init__(self, scene: SceneLike):
        sc = _scene(scene)
        out = _ahcsim.Simulation.open(sc.to_toml(), str(sc.path))
        if isinstance(out, dict):
            _finish(out, _changed(sc))
        self._sim = out
        self.columns: list[str] = list(out.columns)
        self.units: dict[str, str] = dict(zip(out.columns, out.units))

    @property
    def time(self) -> float:
        """Simulated time (s)."""
        return self._sim.time

    @property
    def dt_s(self) -> float:
        """The time step (s)."""
        return self._sim.dt_s

    @property
    def end_s(self) -> float:
        """The scene's duration (s); stepping past it is allowed."""
        return self._sim.end_s

    @property
    def stopped(self) -> bool:
        """Whether a stopping rule (an escape with ``on_escape = "stop"``) ended the run."""
        return self._sim.stopped

    def advance_to(self, t_s: float) -> "Simulation":
        """Steps to the step nearest ``t_s`` (nothing if it is not ahead). A step that
        fails raises :class:`SimulationError` (``result`` None); the state stays where
        it failed."""
        try:
            self._sim.advance_to(float(t_s))
        except RuntimeError as e:
            raise SimulationError(str(e), None, 3) from None  # type: ignore[arg-type]
        return self

    def step(self) -> "Simulation":
        """One step of ``dt_s`` (nothing once a stopping rule ended the run); a step
        that fails raises :class:`SimulationError` as :meth:`advance_to` does."""
        try:
            self._sim.step()
        except RuntimeError as e:
            raise SimulationError(str(e), None, 3) from None  # type: ignore[arg-type]
        return self

    def ahc_input(self) -> dict[str, float] | None:
        """What the AHC controller is given on the next step (the flexible model;
        None for the rigid one, whose AHC acts inside its RK4 stages): ``time_s``, the
        end of the next step (s); ``b_heave_m`` and ``b_heave_rate_m_s``, the hoisting
        point B's heave about its rest height (m) and its rate (m/s) there; ``tension_n``,
        the wire's top tension now (N). Ideal AHC pays out ``b_heave_m`` at
        ``b_heave_rate_m_s``."""
        return self._sim.ahc_input()

    def set_ahc_command(self, payout_m: float, speed_m_s: float) -> "Simulation":
        """Sets the winch's payout (m, positive lengthening the wire below B) and line
        speed (m/s, positive paying out) for the next steps, held until set again, in a
        scene with ``ahc.mode = "external"`` (ValueError otherwise). The acceleration
        is the speed's change over each step, as ideal AHC's. Until set both are 0
        (the drum held), at t = 0 too unless :meth:`set_ahc_start` set them."""
        self._sim.set_ahc_command(float(payout_m), float(speed_m_s))
        return self

    def set_ahc_start(self, payout_m: float, speed_m_s: float) -> "Simulation":
        """As :meth:`set_ahc_command`, and the payout and speed at t = 0 as well: the run
        is built again with the rope in equilibrium under that payout, as ideal AHC's
        starts under B's heave at t = 0 (``state()["b_heave_m"]`` then). Only before the
        first step (ValueError after)."""
        try:
            self._sim.set_ahc_start(float(payout_m), float(speed_m_s))
        except RuntimeError as e:
            raise SimulationError(str(e), None, 3) from None  # type: ignore[arg-type]
        return self

    def row(self) -> np.ndarray:
        """The state now as an array, in :attr:`columns` order."""
        return np.array(self._sim.row(), dtype=np.float64)

    def state(self) -> dict[str, float]:
        """The state now: column name → value (a row of timeseries.csv)."""
        return dict(zip(self.columns, self._sim.row()))

    def __repr__(self) -> str:
        return f"<ahcsim.Simulation t = {self.time:g} s of {self.end_s:g} s>"
