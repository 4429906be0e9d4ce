"""The README's Table 2 comparison from Python (rigid rope, 55 kN, 1000 m, no AHC).

    pip install .            # at the repository root: builds the ahcsim package
    python examples/table2.py

Runs scenes/paper/table2-level{3,4}-rigid.toml in parallel through ahcsim.run_many,
prints each case's ranges in the form of the paper's Table 2 from the numpy series,
and the level 3 case's lift analysis (maximum tension, Rayleigh MPM over 3 h), then
checks them against the figures the README gives for `ahcsim run` (83.02 kN, 86.98 kN).
The Rayleigh MPM is also recomputed here from the window's own series with numpy
(mean + std·√(2 ln(D/Tz)), Tz from the mean up-crossings), apart from the summary.
"""

from pathlib import Path

import numpy as np

import ahcsim

ROOT = Path(__file__).resolve().parents[1]
SCENES = [ROOT / f"scenes/paper/table2-level{n}-rigid.toml" for n in (3, 4)]

ROWS = [
    ("Load displacement (m)", "load_displacement_z_m", 1.0, 2),
    ("Load velocity (m/s)", "load_velocity_z_m_s", 1.0, 2),
    ("Load acceleration (m/s²)", "load_acceleration_z_m_s2", 1.0, 1),
    ("Tension (kN)", "rope_tension_n", 1e-3, 1),
]


def rayleigh_mpm(t: np.ndarray, x: np.ndarray, duration_s: float) -> float:
    """Most probable maximum over duration_s of a narrow-band Gaussian record."""
    mean, std = x.mean(), x.std()
    up = np.count_nonzero((x[:-1] < mean) & (x[1:] >= mean))
    tz = (t[-1] - t[0]) / up
    return mean + std * np.sqrt(2.0 * np.log(duration_s / tz))


def main() -> None:
    results = ahcsim.run_many(SCENES)
    print("| Case | " + " | ".join(r[0] for r in ROWS) + " |")
    print("|---|" + "---|" * len(ROWS))
    for scene, r in zip(SCENES, results):
        cells = []
        for _, col, scale, nd in ROWS:
            x = r.series[col] * scale
            cells.append(f"{x.min():+.{nd}f} to {x.max():+.{nd}f}")
        level = scene.stem.split("-")[1]
        print(f"| ahcsim, {level} | " + " | ".join(cells) + " |")

    r = results[0]
    a = r.summary["analysis"]
    tension = a["quantities"]["rope_tension_n"]
    peak_kn = r.series["rope_tension_n"].max() / 1e3
    mpm_kn = tension["mpm_rayleigh"]["mpm"] / 1e3
    print(f"\nlevel 3: max tension {peak_kn:.2f} kN, Rayleigh MPM over "
          f"{a['reference_duration_s'] / 3600:.0f} h {mpm_kn:.2f} kN "
          f"(window {a['start_s']:.0f}–{a['end_s']:.0f} s)")

    t = r.series["time_s"]
    w = (t >= a["start_s"] - 1e-9) & (t <= a["end_s"] + 1e-9)
    own = rayleigh_mpm(t[w], r.series["rope_tension_n"][w], a["reference_duration_s"]) / 1e3
    print(f"         the same MPM from the series with numpy: {own:.2f} kN")

    assert f"{peak_kn:.2f}" == "83.02", peak_kn
    assert f"{mpm_kn:.2f}" == "86.98", mpm_kn
    assert abs(own - mpm_kn) < 0.05, (own, mpm_kn)
    print("matches the README (ahcsim run scenes/paper/table2-level3-rigid.toml)")


if __name__ == "__main__":
    main()
