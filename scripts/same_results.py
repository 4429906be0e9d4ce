#!/usr/bin/env python3
"""Do two ahcsim binaries give the same bytes? Runs every bundled scene (scenes/paper,
contact, bare, examples), cut to --duration seconds, with binary A and binary B and
compares timeseries.csv and summary.json byte for byte. For refactors that must leave
every result as it is.

    python3 scripts/same_results.py OLD_BINARY NEW_BINARY [--duration 10] [--jobs 2]

Exit 0 when every scene gives identical files, 1 otherwise (the differing scenes are
listed).
"""
import argparse
import concurrent.futures
import filecmp
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cut_scene(src, dst, duration):
    """A copy of scene `src` at `dst` lasting at most `duration` s, its relative file
    paths made absolute."""
    text = open(src, encoding="utf-8").read()
    m = re.search(r"^duration_s\s*=\s*([0-9.eE+-]+)", text, re.M)
    if m and float(m.group(1)) > duration:
        text = text[: m.start(1)] + repr(float(duration)) + text[m.end(1):]
    base = os.path.dirname(os.path.abspath(src))

    def absolute(m):
        return f'{m.group(1)}"{os.path.normpath(os.path.join(base, m.group(2)))}"'

    text = re.sub(r'^((?:record|rao_file)\s*=\s*)"([^"]+)"', absolute, text, flags=re.M)
    open(dst, "w", encoding="utf-8").write(text)


def run(binary, scene, out):
    p = subprocess.run([binary, "run", scene, "--out", out], capture_output=True, text=True)
    return p.returncode, p.stderr.strip().splitlines()[-1:] if p.stderr else []


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    scenes = []
    for sub in ["paper", "contact", "bare", "examples"]:
        d = os.path.join(ROOT, "scenes", sub)
        scenes += [os.path.join(d, f) for f in sorted(os.listdir(d)) if f.endswith(".toml")]
    work = tempfile.mkdtemp(prefix="same-results-")
    jobs = []
    for s in scenes:
        name = os.path.splitext(os.path.basename(s))[0]
        cut = os.path.join(work, name + ".toml")
        cut_scene(s, cut, a.duration)
        for tag, binary in [("old", a.old), ("new", a.new)]:
            jobs.append((name, tag, binary, cut, os.path.join(work, tag, name)))
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        codes = dict(
            zip([(j[0], j[1]) for j in jobs], ex.map(lambda j: run(j[2], j[3], j[4]), jobs))
        )
    bad = []
    for s in scenes:
        name = os.path.splitext(os.path.basename(s))[0]
        (co, eo), (cn, en) = codes[(name, "old")], codes[(name, "new")]
        same = co == cn
        for f in ["timeseries.csv", "summary.json"]:
            po, pn = (os.path.join(work, t, name, f) for t in ("old", "new"))
            if os.path.exists(po) != os.path.exists(pn):
                same = False
            elif os.path.exists(po) and not filecmp.cmp(po, pn, shallow=False):
                same = False
        print(f"{'same' if same else 'DIFFERENT'}  {name}  (exit {co} / {cn})")
        if not same:
            bad.append(name)
    print(f"{len(scenes) - len(bad)} of {len(scenes)} scenes give the same bytes; outputs in {work}")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
