"""The Python package against the `ahcsim` command: the same scene gives the same
columns (every value of timeseries.csv, parsed with float(), bit for bit), the same
summary.json, and the same errors. The command is $AHCSIM_BIN, else
$CARGO_TARGET_DIR/release/ahcsim, else target/release/ahcsim (`cargo build --release`).
"""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

import ahcsim

ROOT = Path(__file__).resolve().parents[2]
TABLE2 = ROOT / "scenes/paper/table2-level3-rigid.toml"
BARE = ROOT / "scenes/bare/line-1000m-heave-direct.toml"


def cli() -> Path:
    if os.environ.get("AHCSIM_BIN"):
        return Path(os.environ["AHCSIM_BIN"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "release" / "ahcsim"


@pytest.fixture(scope="session")
def bin_path() -> Path:
    p = cli()
    if not p.is_file():
        pytest.fail(f"no ahcsim binary at {p}: cargo build --release, or set AHCSIM_BIN")
    return p


def cut(path: Path, duration_s: float, out_dir: Path) -> Path:
    """The scene with a shorter run, written to out_dir (its relative paths made
    absolute), so the command and the package read the same file."""
    s = ahcsim.Scene.load(path)
    s["simulation.duration_s"] = duration_s
    for key in ("sea.record", "bare_line.record", "vessel.rao_file"):
        v = s.get(key)
        if v is not None:
            s[key] = str((path.parent / v).resolve())
    p = out_dir / path.name
    p.write_text(s.to_toml(), encoding="utf-8")
    return p


def cli_run(bin_path: Path, scene: Path, out: Path) -> tuple[dict[str, list[float]], list[str], str]:
    r = subprocess.run([str(bin_path), "run", str(scene), "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    cols = {h: [float(row[i]) for row in rows[1:]] for i, h in enumerate(header)}
    return cols, header, (out / "summary.json").read_text(encoding="utf-8")


@pytest.mark.parametrize("scene,duration", [(TABLE2, 30.0), (BARE, 15.0)])
def test_results_equal_the_command_line(bin_path, tmp_path, scene, duration):
    p = cut(scene, duration, tmp_path)
    cols, header, summary_text = cli_run(bin_path, p, tmp_path / "run")
    r = ahcsim.run(p)
    assert r.columns == header
    for name in header:
        a = r.series[name]
        assert a.dtype == np.float64
        b = np.array(cols[name], dtype=np.float64)
        assert a.shape == b.shape, name
        # Bit for bit (NaN included): the CSV holds shortest round-trip floats.
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), name
    assert r.summary == json.loads(summary_text)
    assert r.summary_json() == summary_text
    # A dict of the same scene, its paths taken from the same folder: the same run.
    d = ahcsim.Scene.load(p).to_dict()
    r2 = ahcsim.run(ahcsim.Scene.from_dict(d, base_dir=p.parent))
    assert r2.summary == r.summary
    for name in header:
        assert np.array_equal(r2.series[name], r.series[name], equal_nan=True)


def test_units_and_dataframe():
    r = ahcsim.run(ahcsim.Scene.load(TABLE2).set("simulation.duration_s", 5.0))
    assert r.units["time_s"] == "s" and r.units["rope_tension_n"] == "N"
    pd = pytest.importorskip("pandas")
    df = r.to_dataframe()
    assert list(df.columns) == r.columns and len(df) == len(r.series["time_s"])
    assert isinstance(df, pd.DataFrame) and df.attrs["units"]["rope_tension_n"] == "N"
    # Time: 5 s at 0.05 s intervals, from the scene (not from the program).
    assert np.allclose(df["time_s"].to_numpy(), np.arange(101) * 0.05, rtol=0, atol=1e-12)


def test_scene_round_trip(tmp_path):
    s = ahcsim.Scene.load(TABLE2)
    with open(TABLE2, "rb") as f:
        assert s.to_dict() == tomllib.load(f)  # Python's own TOML reader
    s["rope.length_m"] = 2000.0
    s.set("load.size_m", [1.0, 2.0, 3.0])
    assert s["rope.length_m"] == 2000.0 and s.get("rope.nothing") is None
    text = s.to_toml()
    back = tomllib.loads(text)
    assert back == s.to_dict()
    assert isinstance(back["rope"]["length_m"], float)
    assert isinstance(back["vessel"]["length_m"], float)
    t = ahcsim.Scene.from_dict(back, base_dir=TABLE2.parent)
    t.validate()
    assert ahcsim.Scene.from_dict(t.to_dict(), base_dir=TABLE2.parent) == t
    # to_dict is a copy: changing it leaves the scene as it was.
    d = t.to_dict()
    d["rope"]["length_m"] = 1.0
    assert t["rope.length_m"] == 2000.0


def test_validation_errors_carry_the_field():
    s = ahcsim.Scene.load(TABLE2)
    s["rope.length_m"] = -5.0
    with pytest.raises(ahcsim.SceneError) as e:
        s.validate()
    assert isinstance(e.value, ValueError)
    assert e.value.field == "rope.length_m"
    assert e.value.file == str(TABLE2)
    assert "outside the allowed range" in e.value.problem
    assert e.value.line is None  # the text was changed: no line to point at
    with pytest.raises(ahcsim.SceneError) as e:
        ahcsim.run(s)
    assert e.value.field == "rope.length_m"
    # Several problems: all of them, the first one's fields on the exception.
    s["load.mass_kg"] = -1.0
    with pytest.raises(ahcsim.SceneError) as e:
        s.validate()
    fields = [x.field for x in e.value.errors]
    assert "rope.length_m" in fields and "load.mass_kg" in fields
    # An unknown field, in a dict scene: named, and the file is <dict>.
    d = ahcsim.Scene.load(TABLE2).to_dict()
    d["rope"]["lenght_m"] = 1000.0
    with pytest.raises(ahcsim.SceneError) as e:
        ahcsim.run(d)
    assert e.value.field.startswith("rope") and e.value.file.endswith("<dict>")
    with pytest.raises(ahcsim.SceneError) as e:
        ahcsim.Scene.load(ROOT / "no-such-scene.toml")
    assert e.value.field == "(file)"
    with pytest.raises(TypeError):
        ahcsim.run(42)
    # A changed scene whose RAO file is bad: the error in that file keeps its line,
    # as the command's does (only the scene's own regenerated text has no lines).
    w = ahcsim.Scene.load(ROOT / "scenes/examples/ss4-jonswap-wamit-rao-rigid.toml")
    w["vessel.rao_file"] = str(ROOT / "tests/fixtures/vessel-data/orcaflex.csv")
    with pytest.raises(ahcsim.SceneError) as e:
        w.validate()
    assert e.value.file.endswith("orcaflex.csv") and e.value.line == 1
    assert "a WAMIT .4 line has 7" in e.value.problem


def test_errors_are_the_command_lines(bin_path):
    # Every bad scene of tests/bad_scenes: each error's text is the command's
    # line for it (after its "error: "), and `check` exits 2.
    bad = sorted((ROOT / "tests/bad_scenes").glob("*.toml"))
    assert len(bad) > 50
    for p in bad:
        rel = os.path.relpath(p, ROOT)
        r = subprocess.run([str(bin_path), "check", rel], capture_output=True, text=True, cwd=ROOT)
        assert r.returncode == 2, (rel, r.stderr)
        cwd = os.getcwd()
        os.chdir(ROOT)
        try:
            with pytest.raises(ahcsim.SceneError) as e:
                ahcsim.Scene.load(rel).validate()
        finally:
            os.chdir(cwd)
        assert "\n".join("error: " + str(x) for x in e.value.errors) == r.stderr.strip(), rel
        assert str(e.value) == "\n".join(str(x) for x in e.value.errors)


def test_stream_equals_one_shot():
    s = ahcsim.Scene.load(BARE).set("simulation.duration_s", 12.0)
    whole = ahcsim.run(s)
    st = ahcsim.stream(s, chunk_rows=97)
    chunks = list(st)
    assert all(len(c["time_s"]) == 97 for c in chunks[:-1]) and len(chunks[-1]["time_s"]) <= 97
    assert st.columns == whole.columns
    for name in whole.columns:
        joined = np.concatenate([c[name] for c in chunks])
        assert np.array_equal(joined.view(np.uint64), whole.series[name].view(np.uint64)), name
    assert st.result is not None and st.result.summary == whole.summary
    assert st.result.events == whole.events
    with pytest.raises(ValueError):
        ahcsim.stream(s, chunk_rows=0)


def test_run_many_keeps_the_input_order():
    base = ahcsim.Scene.load(TABLE2).set("simulation.duration_s", 20.0)
    lengths = [600.0, 1000.0, 1400.0, -1.0]
    scenes = [base.copy().set("rope.length_m", L) for L in lengths]
    results = ahcsim.run_many(scenes, workers=2)
    assert isinstance(results[3], ahcsim.SceneError)
    for L, sc, r in zip(lengths[:3], scenes, results):
        assert r.summary == ahcsim.run(sc).summary
        # The rope length is the scene's: the first row's rope length.
        assert r.series["rope_length_m"][0] == L


def test_example_reproduces_table2():
    # examples/table2.py asserts the README's figures (83.02 kN, 86.98 kN) itself.
    r = subprocess.run([sys.executable, str(ROOT / "examples/table2.py")], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "| ahcsim, level3 | -0.80 to +0.70 | -1.38 to +1.39 | -2.8 to +3.1 | +29.6 to +83.0 |" in r.stdout


@pytest.mark.parametrize("scene,duration", [(TABLE2, 20.0), (BARE, 10.0)])
def test_stepping_gives_the_run_s_rows(scene, duration):
    s = ahcsim.Scene.load(scene).set("simulation.duration_s", duration)
    whole = ahcsim.run(s)
    sim = ahcsim.Simulation(s)
    assert sim.columns == whole.columns and sim.time == 0.0
    t = whole.series["time_s"]
    for k in range(len(t)):
        sim.advance_to(t[k])
        assert sim.time == t[k]
        row = sim.row()
        ref = np.array([whole.series[c][k] for c in whole.columns])
        assert np.array_equal(row.view(np.uint64), ref.view(np.uint64)), (k, t[k])
    st = sim.state()
    assert st["time_s"] == t[-1] and st["rope_tension_n"] == whole.series["rope_tension_n"][-1]
    sim.advance_to(0.0)  # not ahead: nothing
    assert sim.time == t[-1]
    bad = ahcsim.Scene.load(scene).set("simulation.dt_s", -1.0)
    with pytest.raises(ahcsim.SceneError) as e:
        ahcsim.Simulation(bad)
    assert e.value.field == "simulation.dt_s"


FLEX_IDEAL = ROOT / "scenes/paper/table5-level3-25kN-1000m-ahc-on.toml"


def couple(sim: ahcsim.Simulation, controller, t_end: float) -> dict[str, np.ndarray]:
    """Steps `sim` to `t_end` with `controller(inputs) -> (payout_m, speed_m_s)` set
    before each step; the rows at every step."""
    rows = [sim.row()]
    while sim.time < t_end - 0.5 * sim.dt_s:
        sim.set_ahc_command(*controller(sim.ahc_input()))
        sim.step()
        rows.append(sim.row())
    a = np.array(rows)
    return {c: a[:, i] for i, c in enumerate(sim.columns)}


def test_python_controller_matches_ideal_ahc():
    # The controller given B's heave and rate at each step's end, paying them out,
    # is ideal AHC (ahc.mode = "ideal", src/control.rs): the same rows as ahcsim.run.
    duration = 4.0
    ideal = ahcsim.Scene.load(FLEX_IDEAL).set("simulation.duration_s", duration)
    ideal["simulation.output_interval_s"] = ideal["simulation.dt_s"]
    whole = ahcsim.run(ideal)
    ext = ideal.copy().set("ahc.mode", "external")
    sim = ahcsim.Simulation(ext)
    st = sim.state()
    assert st["payout_m"] == 0.0 and abs(st["b_heave_m"]) > 1e-3  # drum held until set
    sim.set_ahc_start(st["b_heave_m"], st["b_heave_velocity_m_s"])
    got = couple(sim, lambda i: (i["b_heave_m"], i["b_heave_rate_m_s"]), duration)
    assert len(got["time_s"]) == len(whole.series["time_s"])
    assert np.ptp(whole.series["payout_m"]) > 0.1
    for c in whole.columns:
        np.testing.assert_allclose(got[c], whole.series[c], rtol=1e-12, atol=0.0, err_msg=c)


def test_python_pd_controller_reduces_the_load_heave():
    # A PD loop on the payout error with feed-forward of B's heave rate, set each
    # step: the load's heave varies less than with AHC off.
    duration = 20.0
    base = ahcsim.Scene.load(FLEX_IDEAL).set("simulation.duration_s", duration)
    off = ahcsim.run(base.copy().set("ahc.mode", "off"))
    sim = ahcsim.Simulation(base.copy().set("ahc.mode", "external"))
    dt = sim.dt_s
    kp, kd = 2.0, 0.1
    state = {"payout": 0.0, "speed": 0.0, "err": 0.0}

    def pd(i):
        err = i["b_heave_m"] - state["payout"]
        v = i["b_heave_rate_m_s"] + kp * err + kd * (err - state["err"]) / dt
        state["err"] = err
        state["speed"] = float(np.clip(v, -2.0, 2.0))
        state["payout"] += state["speed"] * dt
        return state["payout"], state["speed"]

    got = couple(sim, pd, duration)
    keep = off.series["time_s"] >= 5.0
    off_std = np.std(off.series["load_displacement_z_m"][keep])
    mine = got["load_displacement_z_m"][got["time_s"] >= 5.0]
    assert np.std(mine) < 0.5 * off_std, (np.std(mine), off_std)
    assert np.ptp(got["payout_m"]) > 0.1


def test_ahc_command_needs_external_mode():
    sim = ahcsim.Simulation(ahcsim.Scene.load(FLEX_IDEAL).set("simulation.duration_s", 1.0))
    with pytest.raises(ValueError, match="external"):
        sim.set_ahc_command(0.1, 0.0)
    assert ahcsim.Simulation(ahcsim.Scene.load(TABLE2)).ahc_input() is None
    ext = ahcsim.Scene.load(FLEX_IDEAL).set("ahc.mode", "external")
    ext.validate()
    with pytest.raises(ahcsim.SceneError) as e:
        ahcsim.run(ext)  # nothing would set the command
    assert e.value.field == "ahc.mode"
