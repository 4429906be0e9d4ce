#!/usr/bin/env python3
"""Checks a run's timeseries.parquet with pyarrow, a reader independent of ahcsim.

For a flexible scene (the paper's 55 kN / 1000 m / level 3, AHC on, cut to 20 s) and a
rigid one (scenes/examples/ss4-jonswap-rao-rigid.toml, 20 s), each run with
`[output] series_format = "both"`:

1. pyarrow reads timeseries.parquet: the same column names, in the same order, as the
   CSV's header, every column float64 and not nullable;
2. every value equals the CSV's (parsed by Python's float(), which rounds correctly;
   the CSV holds shortest round-trip decimals), compared as exact floats;
3. each field's metadata `unit` is the unit the column name ends in (`_n` N, `_m` m,
   `_s` s, …) and, for every column, the unit summary.json gives that quantity;
4. the file's key-value metadata names the scene, its sha256 and the seed as
   summary.json does, dt_s as the scene sets it, and status `complete`.
5. with `along_line_interval_s` (the flexible scene), along_line.parquet holds the
   along_line.csv's rows, `segment` as int64 and the rest float64 with their units.

usage: parquet_check.py AHCSIM_BINARY          (pyarrow from pip: pyarrow>=14)
"""

import csv
import json
import os
import re
import subprocess
import sys
import tempfile

import pyarrow as pa
import pyarrow.parquet as pq

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = [
    "scenes/paper/table5-level3-55kN-1000m-ahc-on.toml",
    "scenes/examples/ss4-jonswap-rao-rigid.toml",
]

# The unit a column's name ends in (the project's naming rule: SI, the unit in the name), longest first.
SUFFIXES = [
    ("_m_s2", "m/s^2"),
    ("_m_s", "m/s"),
    ("_n_m", "N*m"),
    ("_rad", "rad"),
    ("_n", "N"),
    ("_m", "m"),
    ("_s", "s"),
]


def scene_text(path, duration_s):
    """The scene with its duration cut, relative file paths made absolute, and both
    series formats asked for."""
    base = os.path.dirname(os.path.join(REPO, path))
    out = []
    for line in open(os.path.join(REPO, path)):
        line = re.sub(r"^duration_s = .*", f"duration_s = {duration_s}", line)
        m = re.match(r'^(\w+) = "(\.\./[^"]*|[^"/]*\.csv)"', line)
        if m:
            line = f'{m.group(1)} = "{os.path.normpath(os.path.join(base, m.group(2)))}"\n'
        out.append(line)
    text = "".join(out)
    assert "[output]" not in text, f"{path} has an [output] section already"
    along = 'along_line_interval_s = 1.0\n' if 'model = "flexible"' in text else ""
    return text + '\n[output]\nseries_format = "both"\n' + along


def check(binary, path, tmp):
    name = os.path.basename(path)[:-5]
    scene = os.path.join(tmp, name + ".toml")
    with open(scene, "w") as f:
        f.write(scene_text(path, 20.0))
    out = os.path.join(tmp, name)
    subprocess.run([binary, "run", scene, "--out", out], check=True, stdout=subprocess.DEVNULL)
    table = pq.read_table(os.path.join(out, "timeseries.parquet"))
    with open(os.path.join(out, "timeseries.csv")) as f:
        rows = list(csv.reader(f))
    summary = json.load(open(os.path.join(out, "summary.json")))
    header, body = rows[0], rows[1:]
    fails = []
    if table.column_names != header:
        fails.append(f"columns {table.column_names} != CSV header {header}")
    if table.num_rows != len(body):
        fails.append(f"{table.num_rows} rows != CSV's {len(body)}")
    for j, col in enumerate(header):
        if col not in table.column_names:
            continue
        field = table.schema.field(col)
        if field.type != pa.float64() or field.nullable:
            fails.append(f"{col}: type {field.type}, nullable {field.nullable}")
        values = table.column(col).to_pylist()
        diff = [i for i, (v, r) in enumerate(zip(values, body)) if v != float(r[j])]
        if diff:
            i = diff[0]
            fails.append(f"{col}: {len(diff)} values differ, first row {i}: {values[i]!r} vs {body[i][j]}")
        unit = (field.metadata or {}).get(b"unit", b"<none>").decode()
        q = summary["quantities"].get(col)
        if q is not None and q["unit"] != unit:
            fails.append(f"{col}: unit {unit!r}, summary.json says {q['unit']!r}")
        named = next((u for suffix, u in SUFFIXES if col.endswith(suffix)), None)
        if named is not None and unit != named:
            fails.append(f"{col}: unit {unit!r}, its name says {named!r}")
    kv = pq.read_metadata(os.path.join(out, "timeseries.parquet")).metadata or {}
    meta = {k.decode(): v.decode() for k, v in kv.items() if k != b"ARROW:schema"}
    dt = re.search(r"^dt_s = (\S+)", open(scene).read(), re.M).group(1)
    want = {
        "scene_name": summary["scene_name"],
        "scene_sha256": summary["scene_sha256"],
        "seed": str(summary["seed"]),
        "ahcsim_version": summary["ahcsim_version"],
        "status": "complete",
    }
    for k, v in want.items():
        if meta.get(k) != v:
            fails.append(f"metadata {k} = {meta.get(k)!r}, want {v!r}")
    if float(meta.get("dt_s", "nan")) != float(dt):
        fails.append(f"metadata dt_s = {meta.get('dt_s')!r}, the scene says {dt}")
    along = os.path.join(out, "along_line.parquet")
    if os.path.exists(along):
        fails += check_along_line(along, os.path.join(out, "along_line.csv"))
    elif 'model = "flexible"' in open(scene).read():
        fails.append("no along_line.parquet")
    size = (os.path.getsize(os.path.join(out, "timeseries.parquet")), os.path.getsize(os.path.join(out, "timeseries.csv")))
    print(f"{path}: {table.num_rows} rows x {table.num_columns} columns; parquet {size[0]} B, csv {size[1]} B"
          + ("" if not fails else "\n  " + "\n  ".join(fails)))
    return not fails


def check_along_line(pq_path, csv_path):
    """along_line.parquet against along_line.csv: values, types, units."""
    table = pq.read_table(pq_path)
    with open(csv_path) as f:
        rows = list(csv.reader(f))
    fails = []
    if table.column_names != rows[0]:
        fails.append(f"along_line: columns {table.column_names} != {rows[0]}")
        return fails
    for j, col in enumerate(rows[0]):
        field = table.schema.field(col)
        want = pa.int64() if col == "segment" else pa.float64()
        if field.type != want:
            fails.append(f"along_line {col}: type {field.type}, want {want}")
        values = table.column(col).to_pylist()
        parse = int if col == "segment" else float
        if values != [parse(r[j]) for r in rows[1:]]:
            fails.append(f"along_line {col}: values differ from the CSV")
        unit = (field.metadata or {}).get(b"unit", b"<none>").decode()
        named = next((u for suffix, u in SUFFIXES if col.endswith(suffix)), None)
        if named is not None and unit != named and col != "curvature_1_m":
            fails.append(f"along_line {col}: unit {unit!r}, its name says {named!r}")
    if table.schema.field("curvature_1_m").metadata.get(b"unit") != b"1/m":
        fails.append("along_line curvature_1_m: unit is not 1/m")
    print(f"  along_line.parquet: {table.num_rows} rows, {os.path.getsize(pq_path)} B; csv {os.path.getsize(csv_path)} B")
    return fails


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    binary = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory() as tmp:
        ok = all([check(binary, p, tmp) for p in SCENES])
    print("parquet check:", "passed" if ok else "FAILED")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
