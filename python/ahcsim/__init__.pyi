"""Type hints of the ahcsim package (docs/python.md)."""

import os
from pathlib import Path
from typing import Any, Iterable, Iterator, Mapping

import numpy as np
import numpy.typing as npt

__version__: str

Array = npt.NDArray[np.float64]
SceneLike = Scene | str | os.PathLike[str] | Mapping[str, Any]

class SceneError(ValueError):
    """Bad scene input, as ``ahcsim check`` reports it (the command's exit code 2)."""

    field: str
    """Dotted path of the field, e.g. ``rope.length_m`` (``(file)`` for the file itself)."""
    file: str
    problem: str
    line: int | None
    column: int | None
    errors: list[SceneError]
    def __init__(self, errors: list[dict[str, Any]]) -> None: ...

class SimulationError(RuntimeError):
    """A run that stopped early (the command's exit code 3); ``result`` is the partial run."""

    result: Result
    exit_code: int

class Result:
    columns: list[str]
    """timeseries.csv's columns, in order."""
    units: dict[str, str]
    series: dict[str, Array]
    """Column name → float64 array, the values of timeseries.csv bit for bit."""
    summary: dict[str, Any]
    """summary.json as a dict."""
    events: list[dict[str, Any]]
    """``{"time_s": float, "level": "INFO" | "WARN" | "ERROR", "text": str}``, in time order."""
    @property
    def complete(self) -> bool: ...
    def summary_json(self) -> str: ...
    def to_dataframe(self) -> Any:
        """A pandas DataFrame of the series (ImportError without pandas)."""

class Scene:
    path: Path
    def __init__(self, data: Mapping[str, Any], path: str | os.PathLike[str] | None = None) -> None: ...
    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Scene: ...
    @classmethod
    def from_dict(cls, data: Mapping[str, Any], base_dir: str | os.PathLike[str] | None = None) -> Scene: ...
    def to_dict(self) -> dict[str, Any]: ...
    def to_toml(self) -> str: ...
    def copy(self) -> Scene: ...
    def get(self, path: str, default: Any = None) -> Any: ...
    def __getitem__(self, path: str) -> Any: ...
    def __setitem__(self, path: str, value: Any) -> Scene: ...
    def __delitem__(self, path: str) -> None: ...
    def set(self, path: str, value: Any) -> Scene: ...
    def validate(self) -> Scene: ...

class Stream:
    columns: list[str]
    result: Result | None
    """The summary and events, once the chunks are read (``series`` empty)."""
    def __init__(self, scene: SceneLike, chunk_rows: int = 10_000) -> None: ...
    def __iter__(self) -> Iterator[dict[str, Array]]: ...
    def __next__(self) -> dict[str, Array]: ...

class Simulation:
    """A run stepped from Python; its rows are the run's, bit for bit."""

    columns: list[str]
    units: dict[str, str]
    def __init__(self, scene: SceneLike) -> None: ...
    @property
    def time(self) -> float: ...
    @property
    def dt_s(self) -> float: ...
    @property
    def end_s(self) -> float: ...
    @property
    def stopped(self) -> bool: ...
    def advance_to(self, t_s: float) -> Simulation: ...
    def step(self) -> Simulation:
        """One step of ``dt_s``."""
    def ahc_input(self) -> dict[str, float] | None:
        """The AHC controller's inputs for the next step: ``time_s``, ``b_heave_m``,
        ``b_heave_rate_m_s`` (B's heave about rest and its rate at that step's end),
        ``tension_n`` (top tension now); None for the rigid model."""
    def set_ahc_command(self, payout_m: float, speed_m_s: float) -> Simulation:
        """``ahc.mode = "external"``: the payout (m) and line speed (m/s) for the next
        steps, held until set again (0, 0 until set)."""
    def set_ahc_start(self, payout_m: float, speed_m_s: float) -> Simulation:
        """As ``set_ahc_command``, and the state at t = 0 (the run built again under it);
        before the first step only."""
    def row(self) -> Array: ...
    def state(self) -> dict[str, float]: ...

def check(scene: SceneLike) -> Scene: ...
def run(scene: SceneLike) -> Result: ...
def run_many(scenes: Iterable[SceneLike], workers: int | None = None) -> list[Result | Exception]: ...
def stream(scene: SceneLike, chunk_rows: int = 10_000) -> Stream: ...
