#!/usr/bin/env python3
"""Checks a recording with the real rerun viewer (PyPI rerun-sdk==0.36.3).

1. Runs 20 s of the paper's 55 kN / 1000 m / level 3 scene (AHC off, so slack
   events appear) with --record.
2. `rerun rrd verify` must accept the file; a second recording of the scene must
   hold the same data (`rerun rrd compare`; the bytes differ by rerun's ids), one
   with a lighter load must not.
3. `rerun rrd stats` must list the sim_time timeline and the expected entities; a
   2 s recording of a sheave-contact scene must list the contact model's entities.
4. A headless viewer screenshot (Vulkan on the CPU, mesa's llvmpipe) must not be
   a blank image: it needs many distinct colours and a spread of brightness.
5. The deck close-up must show the rig. Its region in the screenshot follows from
   the blueprint (src/observe/layout.rs: the left column's width share, the deck
   row's height share, read from that file) and the viewer's chrome (top bar and
   collapsed time panel, 28 of 720 logical pixels each, the view's tab 24). In
   that region at least 8 % of the pixels must be rig, not background (brighter
   than 130 of 255 or saturated, max - min channel > 90: the 3D view's background
   gradient and grid are darker and grey), and at least 0.2 % the A-frame's
   orange. Measured on 20 s of the paper scene: 17.2 % and 0.68 % with this
   layout; 3.9 % and 0.06 % with the old one (the whole line framed, the
   blueprint tree in that region), which fails both.

usage: rerun_check.py AHCSIM_BINARY [SCREENSHOT.png]
"""

import os
import re
import socket
import subprocess
import sys
import tempfile

from PIL import Image

EXPECTED = [
    "/world/ship",
    "/world/ship/hull",
    "/world/ship/a_frame",
    "/world/ship/sheave",
    "/world/ship/drum",
    "/world/ship/deck",
    "/world/ship/lead",
    "/world/rope/top",
    "/world/rope/bottom",
    "/world/sea",
    "/world/rope/segments",
    "/world/rope/centerline",
    "/world/load",
    "/plots/tension/top_kN",
    "/plots/tension/load_kN",
    "/plots/load/displacement_m",
    "/plots/ship/heave_m",
    "/plots/winch/payout_m",
    "/events",
]


def layout_share(root, name):
    text = open(os.path.join(root, "src/observe/layout.rs")).read()
    return float(re.search(rf"pub const {name}: f32 = ([0-9.]+);", text).group(1))


def deck_region(root, w, h):
    """The deck view's inside (pixels, x0, y0, x1, y1) less 3 % margins."""
    top, bottom, tab = 28 / 720 * h, h - 28 / 720 * h, 24 / 720 * h
    x1 = layout_share(root, "LEFT_COLUMN_SHARE") * w
    y1 = top + layout_share(root, "DECK_ROW_SHARE") * (bottom - top)
    y0 = top + tab
    mx, my = 0.03 * x1, 0.03 * (y1 - y0)
    return int(mx), int(y0 + my), int(x1 - mx), int(y1 - my)


def rig_fractions(img, box):
    """Fractions of the pixels in `box` that are rig and that are A-frame orange."""
    raw = img.crop(box).tobytes()
    n = rig = orange = 0
    for i in range(0, len(raw), 3):
        r, g, b = raw[i], raw[i + 1], raw[i + 2]
        n += 1
        if (r + g + b) / 3 > 130 or max(r, g, b) - min(r, g, b) > 90:
            rig += 1
        if r > 180 and 70 < g < 170 and b < 90:
            orange += 1
    return rig / n, orange / n


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    binary = sys.argv[1]
    shot_out = sys.argv[2] if len(sys.argv) > 2 else None
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    with tempfile.TemporaryDirectory() as wd:
        base = os.path.join(root, "scenes/paper/table5-level3-55kN-1000m-ahc-off.toml")
        text = open(base).read().replace("duration_s = 600.0", "duration_s = 20.0")
        text = text.replace("../../assets", os.path.join(root, "assets"))
        scene = os.path.join(wd, "scene.toml")
        open(scene, "w").write(text)
        rrd = os.path.join(wd, "run.rrd")
        subprocess.run([binary, "run", scene, "--out", os.path.join(wd, "run"), "--record", rrd],
                       check=True, capture_output=True)
        size = os.path.getsize(rrd)
        print(f"recording: {size / 1e6:.2f} MB for 20 s")

        subprocess.run(["rerun", "rrd", "verify", rrd], check=True)
        stats = subprocess.run(["rerun", "rrd", "stats", rrd], check=True,
                               capture_output=True, text=True).stdout
        lines = {l.split(":")[0].strip() for l in stats.splitlines()}
        missing = [e for e in EXPECTED if e not in lines]
        if missing or "sim_time" not in lines:
            sys.exit(f"recording lacks {missing or ''} {'' if 'sim_time' in lines else 'sim_time'}")
        # AHC is off in this scene: no efficiency curve to misread.
        if "/plots/ahc/efficiency" in lines:
            sys.exit("the AHC-off recording plots an AHC efficiency")
        print(f"entities and sim_time timeline present ({len(EXPECTED)} checked), "
              "no AHC efficiency with AHC off")

        # The same scene again: rerun stamps chunks and rows with time-based ids,
        # so the bytes differ, but `rerun rrd compare` must find the same data;
        # with a lighter load it must not (the comparison can fail).
        again = os.path.join(wd, "again.rrd")
        subprocess.run([binary, "run", scene, "--out", os.path.join(wd, "again"), "--record",
                        again], check=True, capture_output=True)
        same = subprocess.run(["rerun", "rrd", "compare", "--unordered", rrd, again], capture_output=True)
        if same.returncode != 0:
            sys.exit("two recordings of the same scene differ in content:\n"
                     + same.stderr.decode(errors="replace")[-2000:])
        lighter = os.path.join(wd, "lighter.toml")
        open(lighter, "w").write(re.sub(r"(?m)^mass_kg = [0-9.]+", "mass_kg = 9000.0", text))
        other = os.path.join(wd, "other.rrd")
        subprocess.run([binary, "run", lighter, "--out", os.path.join(wd, "other"), "--record",
                        other], check=True, capture_output=True)
        if subprocess.run(["rerun", "rrd", "compare", "--unordered", rrd, other],
                          capture_output=True).returncode == 0:
            sys.exit("rerun rrd compare found a lighter load's recording the same")
        print("the same scene recorded twice: the same content (rerun rrd compare); "
              "a lighter load's differs")

        # The sheave contact model adds its rope over the wheel and its scalar plots.
        cbase = os.path.join(root, "scenes/contact/ss3-55kN-ahc-contact.toml")
        ctext = open(cbase).read().replace("duration_s = 120.0", "duration_s = 2.0")
        cscene = os.path.join(wd, "contact.toml")
        open(cscene, "w").write(ctext)
        crrd = os.path.join(wd, "contact.rrd")
        subprocess.run([binary, "run", cscene, "--out", os.path.join(wd, "crun"), "--record", crrd],
                       check=True, capture_output=True)
        subprocess.run(["rerun", "rrd", "verify", crrd], check=True)
        cstats = subprocess.run(["rerun", "rrd", "stats", crrd], check=True,
                                capture_output=True, text=True).stdout
        clines = {l.split(":")[0].strip() for l in cstats.splitlines()}
        want = ["/world/sheave_contact/rope", "/plots/sheave/wrap_deg",
                "/plots/sheave/contact_force_kN", "/plots/sheave/lateral_offset_mm",
                "/plots/ahc/efficiency"]
        cmissing = [e for e in want if e not in clines]
        if cmissing:
            sys.exit(f"contact recording lacks {cmissing}")
        print(f"contact recording: {len(want)} entities present")

        shot = os.path.join(wd, "shot.png")
        env = dict(os.environ, WGPU_BACKEND="vulkan")
        subprocess.run(["rerun", rrd, "--headless", "--screenshot-to", shot,
                        "--window-size", "1280x720", "--bind", "127.0.0.1",
                        "--port", str(free_port())],
                       check=True, capture_output=True, env=env, timeout=300)
        img = Image.open(shot).convert("RGB")
        raw = img.resize((320, 180)).tobytes()
        pixels = [tuple(raw[i:i + 3]) for i in range(0, len(raw), 3)]
        colours = len(set(pixels))
        grey = [sum(p) / 3 for p in pixels]
        mean = sum(grey) / len(grey)
        spread = (sum((g - mean) ** 2 for g in grey) / len(grey)) ** 0.5
        print(f"screenshot {img.size[0]}x{img.size[1]}: {colours} colours, brightness spread {spread:.1f}")
        if colours < 50 or spread < 10:
            sys.exit("the screenshot looks blank")
        box = deck_region(root, *img.size)
        rig, orange = rig_fractions(img, box)
        print(f"deck view {box}: {100 * rig:.1f} % rig pixels (need 8 %), "
              f"{100 * orange:.2f} % A-frame orange (need 0.2 %)")
        if rig < 0.08 or orange < 0.002:
            sys.exit("the deck view does not show the rig")
        if shot_out:
            img.resize((img.size[0] // 2, img.size[1] // 2)).save(shot_out, optimize=True)
    print("rerun check passed")


if __name__ == "__main__":
    main()
