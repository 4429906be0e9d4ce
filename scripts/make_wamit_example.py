#!/usr/bin/env python3
"""Writes assets/vessel/box-hull.4, the example WAMIT motion RAO file of
scenes/examples/ss4-jonswap-wamit-rao-rigid.toml: the paper's ship (73.3 x 10.2 m,
3.5 m draught) as ahcsim's closed-form box hull gives it (`ahcsim rao`, heave,
pitch, roll) at headings 0-330 deg every 30 deg, at its 60 frequencies, with surge and sway from the
long-wave estimate (the water particles' horizontal motion at mid-draught,
averaged over the length: -i along the wave direction, times e^(-kT/2) and
sinc(k L cos(beta) / 2)) and no yaw. An illustration of the format, not a
diffraction result. Converted to WAMIT's conventions (docs/vessel-data.md):
x forward, y port (surge, sway, roll, pitch change sign), rotations per (A/ULEN)
with ULEN = 10 m, phase a lead.

    python3 scripts/make_wamit_example.py BINARY
"""
import cmath
import csv
import io
import math
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "scenes/examples/ss4-jonswap-rao-rigid.toml")
OUT = os.path.join(ROOT, "assets/vessel/box-hull.4")
ULEN, L, T, G = 10.0, 73.3, 3.5, 9.8
SIGNS = [-1, -1, 1, -1, -1, 1]


def table(binary, heading):
    """`ahcsim rao` of the example scene at `heading`, over 0.15-4.5 rad/s."""
    text = open(SCENE, encoding="utf-8").read()
    text = re.sub(r"^heading_deg\s*=.*$", f"heading_deg = {heading}", text, flags=re.M)
    text = re.sub(r"^omega_min_rad_s\s*=.*$", "omega_min_rad_s = 0.15", text, flags=re.M)
    text = re.sub(r"^omega_max_rad_s\s*=.*$", "omega_max_rad_s = 4.5", text, flags=re.M)
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write(text)
    out = subprocess.run([binary, "rao", f.name], capture_output=True, text=True, check=True)
    os.unlink(f.name)
    return list(csv.DictReader(io.StringIO(out.stdout)))


def main():
    binary = sys.argv[1]
    headings = [30.0 * i for i in range(12)]
    tables = {h: table(binary, h) for h in headings}
    lines = []
    rows = tables[0.0]
    for i, row in enumerate(rows):
        w = float(row["omega_rad_s"])
        per = 2 * math.pi / w
        for h in headings:
            r = tables[h][i]
            k = w * w / G
            b = math.radians(h)
            ke = k * abs(math.cos(b)) * L / 2
            f = math.exp(-k * T / 2) * (1.0 if ke < 1e-9 else math.sin(ke) / ke)
            # ahcsim axes: d = (-cos b, -sin b); the particles move -i along d.
            surge = -1j * -math.cos(b) * f
            sway = -1j * -math.sin(b) * f
            pol = lambda a, p: cmath.rect(a, math.radians(p))
            heave = pol(float(r["heave_amp_m_m"]), float(r["heave_phase_deg"]))
            roll = pol(math.radians(float(r["roll_amp_deg_m"])), float(r["roll_phase_deg"]))
            pitch = pol(math.radians(float(r["pitch_amp_deg_m"])), float(r["pitch_phase_deg"]))
            native = [surge, sway, heave, roll, pitch, 0j]
            for j, z in enumerate(native):
                x = z * SIGNS[j] * (ULEN if j > 2 else 1.0)
                mod, pha = abs(x), math.degrees(cmath.phase(x)) if abs(x) > 0 else 0.0
                lines.append(
                    f"  {per:.8E}  {h:.6E}  {j + 1}  {mod:.8E}  {pha:.6E}  "
                    f"{x.real:.8E}  {x.imag:.8E}"
                )
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    print(f"{OUT}: {len(lines)} lines")


if __name__ == "__main__":
    main()
