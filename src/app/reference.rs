//! The scene reference (`docs/scene-reference.md`): every field of a scene file
//! with its type, unit, default, allowed range and meaning, generated from the
//! scene types themselves — their doc comments and serde defaults, through
//! `schemars` — and from the validator's own range checks, so that it cannot
//! drift from the code (a test regenerates it and compares).

use std::collections::BTreeMap;

use serde_json::{Map, Value};

use crate::input::{FileKind, Scene, file_kind};

/// A range the validator checks on a field: (least, most, unit).
pub type Range = (f64, f64, String);

/// The reference, its ranges gathered by validating every scene file under
/// `dir` (sweep files skipped): the bundled scenes exercise every section.
pub fn scene_reference_from(dir: &std::path::Path) -> crate::error::Result<String> {
    Ok(scene_reference(&checked_ranges_under(dir)?))
}

/// The validator's range checks on every scene file under `dir`, by dotted
/// field (`a.b[2].c` as `a.b.c`), each the widest range seen.
pub fn checked_ranges_under(
    dir: &std::path::Path,
) -> crate::error::Result<BTreeMap<String, Range>> {
    let mut files = vec![];
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).map_err(|e| crate::error::Error::io(&d, e))? {
            let p = e.map_err(|e| crate::error::Error::io(&d, e))?.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "toml") {
                files.push(p);
            }
        }
    }
    files.sort();
    let mut ranges = BTreeMap::new();
    for f in files {
        let text = std::fs::read_to_string(&f).map_err(|e| crate::error::Error::io(&f, e))?;
        if file_kind(&text) != FileKind::Scene {
            continue;
        }
        for (field, lo, hi, unit) in Scene::load(&f)?.checked_ranges() {
            // `a.b[2].c` is `a.b.c` in the reference.
            let mut name = String::new();
            let mut depth = 0;
            for c in field.chars() {
                match c {
                    '[' => depth += 1,
                    ']' => depth -= 1,
                    c if depth == 0 => name.push(c),
                    _ => {}
                }
            }
            let wide: &mut Range = ranges.entry(name).or_insert((lo, hi, unit));
            wide.0 = wide.0.min(lo);
            wide.1 = wide.1.max(hi);
        }
    }
    Ok(ranges)
}

/// The Markdown reference of the scene file. `ranges` holds the validator's
/// range checks by dotted field path (see [`Scene::checked_ranges`]),
/// gathered over the scenes that exercised them.
pub fn scene_reference(ranges: &BTreeMap<String, Range>) -> String {
    let mut out = String::from(
        "# Scene file reference\n\n\
         Generated from the scene types (`src/input/`: their doc comments and defaults; `src/app/reference.rs` writes it) and \
         the validator's range checks on the bundled scenes; the test \
         `scene_reference_is_current` fails when this file is stale, and \
         `AHCSIM_WRITE_REFERENCE=1 cargo test --release scene_reference` rewrites it. A scene \
         is TOML in SI units, the unit in each field's name; unknown keys are rejected and \
         every field is checked before a run (`ahcsim check`). *Allowed* is the range the \
         validator checks on every value (other checks, which tie fields together, are in the \
         error messages); *Default* is what a field left out takes (*required* where there is \
         none, *unset* for an optional field that changes nothing when left out, *see \
         meaning* for one whose default follows from other fields). Sweep and escape-study \
         files are at the end.\n",
    );
    let scene = schemars::schema_for!(Scene);
    document(&mut out, scene.as_value(), "Scene: top level", ranges);
    out.push_str(
        "\n# Sweep and escape-study files\n\n\
         `ahcsim sweep` and `ahcsim escape-study` read these; each run is the base scene with \
         the axes' values set (an axis's `field` is a dotted scene field above).\n",
    );
    let sweep = schemars::schema_for!(crate::study::sweep::SweepSpec);
    document(
        &mut out,
        sweep.as_value(),
        "Sweep: top level",
        &BTreeMap::new(),
    );
    out
}

/// Appends the sections of the root schema `root` (its tables, breadth first).
fn document(out: &mut String, root: &Value, top: &str, ranges: &BTreeMap<String, Range>) {
    let defs = root.get("$defs").and_then(Value::as_object);
    let mut sections = std::collections::VecDeque::from([(String::new(), root.clone())]);
    while let Some((path, obj)) = sections.pop_front() {
        let (table, nested) = table_of(&path, &obj, defs, ranges);
        let title = if path.is_empty() {
            top.to_string()
        } else if obj.get("x-array").is_some() {
            format!("`[[{path}]]`")
        } else {
            format!("`[{path}]`")
        };
        let doc = description(&obj)
            .filter(|_| !path.is_empty())
            .map(|d| format!("{}\n\n", one_line(&d)))
            .unwrap_or_default();
        out.push_str(&format!("\n## {title}\n\n{doc}{table}"));
        sections.extend(nested);
    }
}

/// A table of the object schema `obj`'s fields at `path`, and the nested
/// objects (sections) found in it.
fn table_of(
    path: &str,
    obj: &Value,
    defs: Option<&Map<String, Value>>,
    ranges: &BTreeMap<String, Range>,
) -> (String, Vec<(String, Value)>) {
    let body = resolve(obj, defs);
    let required: Vec<&str> = body
        .get("required")
        .and_then(Value::as_array)
        .map(|a| a.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let mut rows = String::from(
        "| Field | Type | Unit | Default | Allowed | Meaning |\n|---|---|---|---|---|---|\n",
    );
    let mut nested = vec![];
    let empty = Map::new();
    let props = body
        .get("properties")
        .and_then(Value::as_object)
        .unwrap_or(&empty);
    for (name, field) in props {
        let full = if path.is_empty() {
            name.clone()
        } else {
            format!("{path}.{name}")
        };
        let optional = is_optional(field);
        let mut target = resolve(&non_null(field, defs), defs);
        let mut array = false;
        if let Some(items) = target.get("items").map(|i| resolve(i, defs))
            && items.get("properties").is_some()
        {
            (target, array) = (items, true);
        }
        if target.get("properties").is_some() {
            let mut section = target.clone();
            if array && let Some(m) = section.as_object_mut() {
                m.insert("x-array".into(), Value::Bool(true));
            }
            if let (Some(d), Some(m)) = (description(field), section.as_object_mut()) {
                m.insert("description".into(), Value::String(d));
            }
            nested.push((full.clone(), section));
            let (kind, brackets) = if array {
                ("list of tables", format!("[[{full}]]"))
            } else {
                ("table", format!("[{full}]"))
            };
            rows.push_str(&format!(
                "| `{name}` | {kind} | | {} | | {} (`{brackets}` below) |\n",
                match field.get("default") {
                    _ if required.contains(&name.as_str()) => "required".to_string(),
                    _ if optional => "unset".to_string(),
                    Some(d) if array => format!("`{}`", show(d)),
                    _ => "defaults below".to_string(),
                },
                one_line(&description(field).unwrap_or_default())
            ));
            continue;
        }
        let computed = description(field).is_some_and(|d| d.contains("Default:"));
        let default = match field.get("default") {
            Some(Value::Null) | None if optional && computed => "see meaning".to_string(),
            Some(Value::Null) | None if optional => "unset".to_string(),
            Some(v) => format!("`{}`", show(v)),
            None if required.contains(&name.as_str()) => "required".to_string(),
            None => "—".to_string(),
        };
        let allowed = match ranges.get(&full) {
            Some((lo, hi, _)) => format!("{} to {}", num(*lo), num(*hi)),
            None => choices(&target, defs),
        };
        let meaning = description(field).unwrap_or_default();
        rows.push_str(&format!(
            "| `{name}` | {} | {} | {default} | {allowed} | {} |\n",
            type_name(&target, defs),
            unit_of(name, ranges.get(&full)),
            one_line(&meaning)
        ));
    }
    (rows, nested)
}

/// `v` with a `$ref` followed into `defs`.
fn resolve(v: &Value, defs: Option<&Map<String, Value>>) -> Value {
    match v.get("$ref").and_then(Value::as_str) {
        Some(r) => {
            let name = r.rsplit('/').next().unwrap_or(r);
            defs.and_then(|d| d.get(name))
                .cloned()
                .unwrap_or(Value::Null)
        }
        None => v.clone(),
    }
}

/// Whether a field's schema admits null (an `Option`).
fn is_optional(v: &Value) -> bool {
    let null = |t: &Value| t.get("type").and_then(Value::as_str) == Some("null");
    match (v.get("type"), v.get("anyOf")) {
        (Some(Value::Array(ts)), _) => ts.iter().any(|t| t == "null"),
        (_, Some(Value::Array(alts))) => alts.iter().any(null),
        _ => false,
    }
}

/// The schema of a field without its null alternative.
fn non_null(v: &Value, defs: Option<&Map<String, Value>>) -> Value {
    if let Some(Value::Array(alts)) = v.get("anyOf")
        && let Some(a) = alts
            .iter()
            .find(|a| a.get("type").and_then(Value::as_str) != Some("null"))
    {
        return resolve(a, defs);
    }
    resolve(v, defs)
}

fn description(v: &Value) -> Option<String> {
    v.get("description")
        .and_then(Value::as_str)
        .map(str::to_string)
}

/// A type's name as a scene writer sees it.
fn type_name(v: &Value, defs: Option<&Map<String, Value>>) -> String {
    if v.get("oneOf").is_some() || v.get("enum").is_some() || v.get("const").is_some() {
        return "choice".into();
    }
    let t = match v.get("type") {
        Some(Value::String(s)) => s.clone(),
        Some(Value::Array(ts)) => ts
            .iter()
            .filter_map(Value::as_str)
            .find(|s| *s != "null")
            .unwrap_or("")
            .to_string(),
        _ => String::new(),
    };
    match t.as_str() {
        "number" => "number".into(),
        "integer" => "integer".into(),
        "boolean" => "true/false".into(),
        "string" => "text".into(),
        "array" => match v.get("items") {
            Some(i) => format!("list of {}", type_name(&resolve(i, defs), defs)),
            None => "list".into(),
        },
        "" => "value".into(),
        other => other.into(),
    }
}

/// The values an enum takes, each with its meaning.
fn choices(v: &Value, defs: Option<&Map<String, Value>>) -> String {
    let v = resolve(v, defs);
    if let Some(Value::Array(alts)) = v.get("oneOf") {
        let each: Vec<String> = alts
            .iter()
            .map(|a| {
                let name = a
                    .get("const")
                    .or_else(|| a.get("enum").and_then(|e| e.get(0)))
                    .map(show)
                    .unwrap_or_else(|| "…".into());
                match description(a) {
                    Some(d) => format!("`{name}`: {}", one_line(&d)),
                    None => format!("`{name}`"),
                }
            })
            .collect();
        return each.join("<br>");
    }
    if let Some(Value::Array(e)) = v.get("enum") {
        return e
            .iter()
            .map(|x| format!("`{}`", show(x)))
            .collect::<Vec<_>>()
            .join(", ");
    }
    String::new()
}

/// A JSON value as TOML would write it.
fn show(v: &Value) -> String {
    match v {
        Value::String(s) => format!("\"{s}\""),
        Value::Number(n) => n.as_f64().map(num).unwrap_or_else(|| n.to_string()),
        Value::Array(a) => format!("[{}]", a.iter().map(show).collect::<Vec<_>>().join(", ")),
        Value::Object(m) if m.is_empty() => "{}".into(),
        other => other.to_string(),
    }
}

fn num(x: f64) -> String {
    if x != 0.0 && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else if x == x.trunc() {
        format!("{x:.0}")
    } else {
        format!("{x}")
    }
}

/// A doc comment on one line, its rustdoc links (`` [`X`] ``) as plain code.
fn one_line(s: &str) -> String {
    s.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .replace("[`", "`")
        .replace("`]", "`")
        .replace('|', "\\|")
}

/// Unit suffixes of field names and the unit each names (the longest that
/// matches wins).
const UNITS: &[(&str, &str)] = &[
    ("_per_s2", "1/s²"),
    ("_per_s", "1/s"),
    ("_n_s", "N·s"),
    ("_n_m_s_rad", "N·m·s/rad"),
    ("_kg_m3", "kg/m³"),
    ("_kg_m2", "kg·m²"),
    ("_kg_m", "kg/m"),
    ("_m_s2", "m/s²"),
    ("_rad_s2", "rad/s²"),
    ("_rad_s", "rad/s"),
    ("_m_s", "m/s"),
    ("_n_m", "N·m"),
    ("_n_s_m", "N·s/m"),
    ("_m2", "m²"),
    ("_m3", "m³"),
    ("_pa", "Pa"),
    ("_hz", "Hz"),
    ("_deg", "°"),
    ("_rad", "rad"),
    ("_kg", "kg"),
    ("_kn", "kN"),
    ("_n", "N"),
    ("_m", "m"),
    ("_s", "s"),
];

/// The unit a field's name gives, else the validator's, else none.
fn unit_of(name: &str, range: Option<&Range>) -> String {
    UNITS
        .iter()
        .filter(|(suffix, _)| name.ends_with(suffix))
        .max_by_key(|(suffix, _)| suffix.len())
        .map(|(_, u)| u.to_string())
        .or_else(|| range.map(|r| r.2.clone()).filter(|u| !u.is_empty()))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_come_from_the_longest_suffix() {
        assert_eq!(unit_of("water_density_kg_m3", None), "kg/m³");
        assert_eq!(unit_of("speed_m_s", None), "m/s");
        assert_eq!(unit_of("max_torque_n_m", None), "N·m");
        assert_eq!(unit_of("length_m", None), "m");
        assert_eq!(unit_of("kp_per_s", None), "1/s");
        assert_eq!(unit_of("axial_n_s", None), "N·s");
        assert_eq!(unit_of("axial_n_s_m", None), "N·s/m");
        assert_eq!(unit_of("rotational_n_m_s_rad", None), "N·m·s/rad");
        assert_eq!(unit_of("substeps", None), "");
    }
}
