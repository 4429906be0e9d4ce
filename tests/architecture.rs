//! The source tree keeps its shape (docs/architecture.md): imports run one way
//! down the layers, no two files of one layer import each other in a circle, and
//! no source file grows past 600 lines.
//!
//! Imports are read from the code's `crate::` and `super::` paths (grouped ones
//! too, and the crate root's re-exports), comments and string literals left out
//! line by line, up to a file's `#[cfg(test)]` tests. A `mod.rs` declaring and
//! re-exporting its children is not counted as importing them.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::common::root;

/// The library's top-level modules, lowest first. A module may use only those
/// before it (and itself). docs/architecture.md draws the same order.
const LAYERS: &[&str] = &[
    "error", "text", "math", "env", "rope", "control", "contact", "rig", "solver", "observe",
    "input", "model", "study", "app",
];

/// Longest source file, in lines.
const MAX_LINES: usize = 600;

/// Every `.rs` file under `dir`.
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a source file: `src/rig/sheave/mod.rs` is [rig, sheave].
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap();
    let mut parts: Vec<String> = rel
        .iter()
        .map(|c| c.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts.last().is_some_and(|l| l == "mod") {
        parts.pop();
    }
    parts
}

/// The code of a file without comments and string literals (so that a doc link or
/// a message naming a module is not an import), up to its `#[cfg(test)]` tests.
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap_or("");
    let mut out = String::new();
    for line in text.lines() {
        let line = line.split("//").next().unwrap_or("");
        let mut in_str = false;
        let mut prev = ' ';
        for c in line.chars() {
            if c == '"' && prev != '\\' {
                in_str = !in_str;
            } else if !in_str {
                out.push(c);
            }
            prev = c;
        }
        out.push('\n');
    }
    out
}

/// The modules a file's code names: each `crate::a::b…` path (and `super::` paths,
/// resolved), as far as it names a module file that exists.
fn imports(src: &Path, module: &[String], text: &str) -> BTreeSet<Vec<String>> {
    let mut out = BTreeSet::new();
    for start in ["crate::", "super::"] {
        let mut from = 0;
        while let Some(i) = text[from..].find(start) {
            let at = from + i;
            from = at + start.len();
            // Not part of a longer identifier path (e.g. `ahcsim::crate`).
            if at > 0 {
                let c = text[..at].chars().last().unwrap();
                if c.is_alphanumeric() || c == '_' || c == ':' {
                    continue;
                }
            }
            let mut base: Vec<String> = if start == "crate::" {
                vec![]
            } else {
                // The parent module (a mod.rs's module path is already its folder's).
                let mut m = module.to_vec();
                m.pop();
                m
            };
            // Further `super::`s.
            let mut rest = &text[from..];
            while let Some(r) = rest.strip_prefix("super::") {
                base.pop();
                rest = r;
            }
            // `crate::Scene`: an item the crate root re-exports names its module.
            if start == "crate::" {
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if let Some(m) = root_exports(src).get(&name) {
                    out.insert(vec![m.clone()]);
                    continue;
                }
            }
            resolve(src, base, rest, &mut out);
        }
    }
    out
}

/// The items `src/lib.rs` re-exports (`pub use module::{A, B};`), each with the
/// top-level module it comes from.
fn root_exports(src: &Path) -> BTreeMap<String, String> {
    let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap();
    let mut out = BTreeMap::new();
    for line in lib.lines() {
        let Some(rest) = line.trim().strip_prefix("pub use ") else {
            continue;
        };
        let Some((module, items)) = rest.trim_end_matches(';').split_once("::") else {
            continue;
        };
        for item in items.trim_matches(|c| c == '{' || c == '}').split(',') {
            let item = item.trim().rsplit("::").next().unwrap_or("").to_string();
            if !item.is_empty() {
                out.insert(item, module.to_string());
            }
        }
    }
    out
}

/// Adds to `out` the deepest module file that the path at the start of `rest`
/// names below `base`; a `{…}` group adds each of its paths.
fn resolve(src: &Path, base: Vec<String>, rest: &str, out: &mut BTreeSet<Vec<String>>) {
    let head: &str = rest
        .split(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
        .next()
        .unwrap_or("");
    let mut target = base.clone();
    let mut found = base;
    for seg in head.split("::").filter(|s| !s.is_empty()) {
        target.push(seg.to_string());
        let f = src.join(target.join("/")).with_extension("rs");
        let d = src.join(target.join("/")).join("mod.rs");
        if f.is_file() || d.is_file() {
            found = target.clone();
        } else {
            break;
        }
    }
    // `a::{b, c::d}`: each item of the group, from where the path reached.
    if found == target
        && let Some(group) = rest[head.len()..].strip_prefix('{')
    {
        let (mut depth, mut start) = (0usize, 0usize);
        for (i, c) in group.char_indices() {
            match c {
                '{' => depth += 1,
                '}' if depth == 0 => {
                    resolve(src, found.clone(), group[start..i].trim(), out);
                    break;
                }
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    resolve(src, found.clone(), group[start..i].trim(), out);
                    start = i + 1;
                }
                _ => {}
            }
        }
    }
    if !found.is_empty() {
        out.insert(found);
    }
}

struct Tree {
    /// Module path → the modules its file imports.
    edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
    /// Module path → file and its length.
    files: BTreeMap<Vec<String>, (PathBuf, usize)>,
}

fn tree() -> Tree {
    let src = root().join("src");
    let mut files = vec![];
    sources(&src, &mut files);
    let mut t = Tree {
        edges: BTreeMap::new(),
        files: BTreeMap::new(),
    };
    for f in files {
        let m = module_of(&src, &f);
        if m == ["lib"] || m == ["main"] {
            continue;
        }
        let text = std::fs::read_to_string(&f).unwrap();
        let mut deps = imports(&src, &m, &code(&text));
        deps.retain(|d| d != &m);
        t.files.insert(m.clone(), (f, text.lines().count()));
        t.edges.insert(m, deps);
    }
    t
}

/// No module imports one in a higher layer, and every top-level module is in
/// the layer table.
#[test]
fn imports_run_down_the_layers() {
    let t = tree();
    let layer = |m: &[String]| LAYERS.iter().position(|l| *l == m[0]);
    let mut bad = vec![];
    for (m, deps) in &t.edges {
        let Some(lm) = layer(m) else {
            bad.push(format!("{}: not in the layer table", m.join("::")));
            continue;
        };
        for d in deps {
            match layer(d) {
                Some(ld) if ld <= lm => {}
                _ => bad.push(format!("{} imports {}", m.join("::"), d.join("::"))),
            }
        }
    }
    assert!(
        bad.is_empty(),
        "imports against the layer order:\n{}",
        bad.join("\n")
    );
}

/// The file-level import graph has no circle. A module's `mod.rs` declaring and
/// re-exporting its own children is not an import of them.
#[test]
fn no_import_circles() {
    let t = tree();
    let edges: BTreeMap<&Vec<String>, Vec<&Vec<String>>> = t
        .edges
        .iter()
        .map(|(m, deps)| (m, deps.iter().filter(|d| !d.starts_with(m)).collect()))
        .collect();
    // Depth-first search with colours: 1 on the stack, 2 done.
    fn visit<'a>(
        m: &'a Vec<String>,
        edges: &BTreeMap<&'a Vec<String>, Vec<&'a Vec<String>>>,
        colour: &mut BTreeMap<&'a Vec<String>, u8>,
        stack: &mut Vec<&'a Vec<String>>,
    ) -> Option<Vec<String>> {
        colour.insert(m, 1);
        stack.push(m);
        for &d in edges.get(m).map(|v| v.as_slice()).unwrap_or(&[]) {
            match colour.get(d).copied().unwrap_or(0) {
                1 => {
                    let i = stack.iter().position(|s| *s == d).unwrap();
                    return Some(stack[i..].iter().map(|s| s.join("::")).collect());
                }
                0 => {
                    if let Some(c) = visit(d, edges, colour, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        colour.insert(m, 2);
        None
    }
    let mut colour = BTreeMap::new();
    for m in edges.keys() {
        if colour.get(m).copied().unwrap_or(0) == 0
            && let Some(circle) = visit(m, &edges, &mut colour, &mut vec![])
        {
            panic!("import circle: {}", circle.join(" → "));
        }
    }
}

/// The check above can fail: a made-up upward import is found.
#[test]
fn the_layer_check_sees_an_upward_import() {
    let src = root().join("src");
    let m = vec!["rig".to_string(), "line".to_string()];
    let deps = imports(&src, &m, &code("use crate::solver::chain::DirectChain;\n"));
    assert!(
        deps.contains(&vec!["solver".to_string(), "chain".to_string()]),
        "{deps:?}"
    );
    let deps = imports(
        &src,
        &m,
        &code("/// [`crate::solver`]\nlet s = \"crate::model\";\n"),
    );
    assert!(
        deps.is_empty(),
        "comments and strings are not imports: {deps:?}"
    );
}

/// No source file is longer than [`MAX_LINES`].
#[test]
fn no_source_file_over_600_lines() {
    let t = tree();
    let long: Vec<String> = t
        .files
        .values()
        .filter(|(_, n)| *n > MAX_LINES)
        .map(|(f, n)| format!("{} ({n} lines)", f.display()))
        .collect();
    assert!(long.is_empty(), "split these files: {}", long.join(", "));
}
