//! Where things are in a TOML source file: byte spans to line/column, and dotted
//! field paths to spans (and back), so every input error can point at its place.

use std::path::Path;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::error::{InputError, InputErrors};

/// A parsed TOML document kept beside its text, for locating fields.
pub struct SourceMap<'a> {
    text: &'a str,
    root: Option<Spanned<DeTable<'a>>>,
}

impl<'a> SourceMap<'a> {
    /// Parses `text` for spans only (the typed parse is done separately by serde).
    pub fn new(text: &'a str) -> Self {
        // Recoverable parse: a document with e.g. a duplicate key still maps.
        let (root, _) = DeTable::parse_recoverable(text);
        let root = Some(root);
        SourceMap { text, root }
    }

    /// 1-based (line, column) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = self.text[line_start..offset].chars().count() + 1;
        (line, column)
    }

    /// The span of the value at a dotted path such as `rope.diameter_m` or
    /// `vessel.rao.omega_rad_s[3]`; for a path whose last key is absent, the span
    /// of the deepest table that exists (so a missing field points at its table).
    pub fn span_of(&self, path: &str) -> Option<std::ops::Range<usize>> {
        let root = self.root.as_ref()?;
        let mut table: &DeTable = root.get_ref();
        let mut best = None;
        let parts: Vec<&str> = path.split('.').collect();
        for (i, part) in parts.iter().enumerate() {
            let (key, index) = split_index(part);
            let (_, value) = table.get_key_value(key)?;
            let mut value: &Spanned<DeValue> = value;
            if let Some(ix) = index {
                match value.get_ref().as_array().and_then(|a| a.get(ix)) {
                    Some(v) => value = v,
                    None => return Some(value.span()),
                }
            }
            best = Some(value.span());
            if i + 1 < parts.len() {
                match value.get_ref().as_table() {
                    Some(t) => table = t,
                    None => return best,
                }
            }
        }
        best
    }

    /// A toml/serde error on this document as an input error with line, column and
    /// the dotted path of the field it points at.
    pub fn input_error(&self, e: &toml::de::Error, file: &Path) -> InputErrors {
        let (line, column, field) = match e.span() {
            Some(span) => {
                let (l, c) = self.line_col(span.start);
                // A key given twice: the map holds the first, so the path at
                // the second is its table's; the key written there names it.
                let dup = e.message().contains("duplicate key");
                let missing = e
                    .message()
                    .strip_prefix("missing field `")
                    .and_then(|m| m.split('`').next());
                let field = if let Some(name) = missing {
                    // A missing field is named with its table's path (the
                    // document's, where the span is the whole text).
                    let whole = span.start == 0 && span.end >= self.text.trim_end().len();
                    let table =
                        !whole && matches!(self.text.as_bytes().get(span.start), Some(b'[' | b'{'));
                    match self.path_at(span.start).filter(|_| table) {
                        Some(t) => Some(format!("{t}.{name}")),
                        None => Some(name.to_string()),
                    }
                } else if dup {
                    self.bare_key_at(span.start)
                        .or_else(|| self.path_at(span.start))
                } else {
                    self.path_at(span.start)
                        .or_else(|| self.bare_key_at(span.start))
                }
                .unwrap_or_else(|| "(document)".into());
                (Some(l), Some(c), field)
            }
            None => (None, None, "(document)".into()),
        };
        let at = e
            .span()
            .and_then(|sp| self.text.get(sp.start..))
            .unwrap_or("");
        InputErrors(vec![InputError {
            file: file.to_path_buf(),
            line,
            column,
            message: written_as(at, &field, plain_types(e.message().trim())),
            field,
        }])
    }

    /// The bare key written at `offset` (a duplicate key, which the map leaves
    /// out), if the text there is one.
    fn bare_key_at(&self, offset: usize) -> Option<String> {
        let rest = self.text.get(offset..)?;
        let key: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == '-')
            .collect();
        let after = rest[key.len()..].trim_start();
        if key.is_empty() || !after.starts_with('=') {
            return None;
        }
        // Under the last `[table]` header before it (an array of tables, `[[…]]`,
        // has no dotted name of its own).
        let table = self.text[..offset]
            .lines()
            .rev()
            .map(str::trim)
            .find(|l| l.starts_with('['))
            .filter(|l| !l.starts_with("[["))
            .and_then(|l| l.strip_prefix('['))
            .and_then(|l| l.split(']').next())
            .map(str::trim);
        Some(match table {
            Some(t) if !t.is_empty() => format!("{t}.{key}"),
            _ => key,
        })
    }

    /// The dotted path of the innermost key whose key or value contains `offset`.
    pub fn path_at(&self, offset: usize) -> Option<String> {
        let root = self.root.as_ref()?;
        let mut path = Vec::new();
        walk(root.get_ref(), offset, &mut path);
        if path.is_empty() {
            None
        } else {
            Some(path.join("."))
        }
    }
}

/// A message about a value said in terms of how it is written (`at`, the text
/// from the value on): a date, not "a table"; an array of tables for a table;
/// an integer beyond 64 bits.
fn written_as(at: &str, field: &str, msg: String) -> String {
    let b = at.as_bytes();
    let digits =
        |r: std::ops::Range<usize>| r.clone().all(|i| b.get(i).is_some_and(u8::is_ascii_digit));
    let date = digits(0..4) && b.get(4) == Some(&b'-') && digits(5..7);
    let time = digits(0..2) && b.get(2) == Some(&b':') && digits(3..5);
    if (date || time) && msg.contains("invalid type: a table") {
        return msg.replace("invalid type: a table", "invalid type: a TOML date or time");
    }
    let table_as_array = msg.contains("invalid type: an array")
        || msg.contains("wanted exactly 1 element")
        || msg.contains("expected a table");
    if at.starts_with("[[") && !field.contains('[') && table_as_array {
        return format!(
            "written as an array of tables ([[{field}]]); it is one table: write [{field}]"
        );
    }
    if msg.contains(" as i128,") {
        return format!(
            "{} is beyond a TOML integer's range (at most 2⁶³ − 1); write it as a float if \
             it is meant (e.g. 1e20)",
            at.split(|c: char| c.is_whitespace() || c == ',' || c == ']')
                .next()
                .unwrap_or("the integer")
        );
    }
    msg
}

/// serde's Rust type names in a message put in words a scene's author uses.
fn plain_types(msg: &str) -> String {
    let mut m = msg.to_string();
    for (rust, words) in [
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected u64", "expected a whole number, 0 or more"),
        ("expected u8", "expected a whole number, 0 or more"),
        ("expected u32", "expected a whole number, 0 or more"),
        ("expected usize", "expected a whole number, 0 or more"),
        ("expected i64", "expected a whole number"),
        ("invalid type: map,", "invalid type: a table,"),
        ("invalid type: sequence,", "invalid type: an array,"),
        ("expected a sequence", "expected an array"),
    ] {
        m = m.replace(rust, words);
    }
    if m.contains("invalid type: floating point") && m.contains("expected a whole number") {
        m.push_str(" (write it without a decimal point)");
    }
    // "expected struct Ahc" (a section given as a value): a table.
    if let Some(i) = m.find("expected struct ") {
        let end = m[i + 16..]
            .find(|c: char| !c.is_ascii_alphanumeric())
            .map_or(m.len(), |k| i + 16 + k);
        m.replace_range(i..end, "expected a table");
    }
    m
}

fn split_index(part: &str) -> (&str, Option<usize>) {
    if let Some(open) = part.find('[')
        && let Some(close) = part.rfind(']')
        && let Ok(ix) = part[open + 1..close].parse()
    {
        return (&part[..open], Some(ix));
    }
    (part, None)
}

fn walk<'t, 'd>(table: &'t DeTable<'d>, offset: usize, path: &mut Vec<String>) {
    // A key whose key or value span holds the offset is the answer; otherwise the
    // offset lies in the body of a `[table]` or `[[array]]` element, whose header
    // is the last one before it.
    let mut header: Option<(String, &'t DeTable<'d>, usize)> = None;
    let mut consider = |name: String, t: &'t DeTable<'d>, start: usize| {
        if start <= offset && header.as_ref().is_none_or(|(_, _, s)| start > *s) {
            header = Some((name, t, start));
        }
    };
    for (key, value) in table.iter() {
        let (kspan, vspan) = (key.span(), value.span());
        let sub = value.get_ref().as_table();
        if kspan.contains(&offset) || (vspan.contains(&offset) && sub.is_none()) {
            path.push(key.get_ref().to_string());
            return;
        }
        if vspan.contains(&offset)
            && let Some(t) = sub
        {
            path.push(key.get_ref().to_string());
            walk(t, offset, path);
            return;
        }
        if let Some(t) = sub {
            consider(key.get_ref().to_string(), t, kspan.start);
        }
        if let Some(items) = value.get_ref().as_array() {
            for (i, item) in items.iter().enumerate() {
                if let Some(t) = item.get_ref().as_table() {
                    consider(format!("{}[{i}]", key.get_ref()), t, item.span().start);
                }
            }
        }
    }
    if let Some((name, t, _)) = header {
        path.push(name);
        walk(t, offset, path);
    }
}

/// Every type error of a document that serde stops at one by one: after the
/// first (`first`, on `text`), the field it names is taken out (a missing
/// field stood in for) and the rest deserialized again; where the field is
/// then missing, stand-ins are tried in its place (an enum's first variant, a
/// value of each type), and never reported. It ends when the document reads or
/// an error names no field that can be taken out or stood in for. Each error
/// keeps its place in `text`; in file order.
pub fn type_errors<T: serde::de::DeserializeOwned>(
    text: &str,
    first: &toml::de::Error,
    file: &Path,
) -> InputErrors {
    let map = SourceMap::new(text);
    let mut errors = map.input_error(first, file);
    let Ok(mut table) = text.parse::<toml::Table>() else {
        return errors;
    };
    // A required field taken out is put back as the first stand-in of a type
    // it reads as (never reported: only the type errors are).
    let stand_ins = [
        toml::Value::Float(1.0),
        toml::Value::Integer(1),
        toml::Value::String("x".into()),
        toml::Value::Boolean(false),
        toml::Value::Array(vec![]),
        toml::Value::Table(toml::Table::new()),
    ];
    let next_error = |table: &toml::Table| -> Option<InputError> {
        let again = toml::to_string(table).ok()?;
        let e = toml::from_str::<T>(&again).err()?;
        Some(SourceMap::new(&again).input_error(&e, file).0.remove(0))
    };
    let mut removed: Vec<String> = vec![];
    'errors: for _ in 0..64 {
        let last_err = errors.0.last().expect("one error").clone();
        let last = last_err.field.clone();
        if removed.contains(&last) {
            break;
        }
        // A field in error is taken out; a missing one (nothing to take out)
        // is stood in for at once.
        let had = set_path(&mut table, &last, None);
        removed.push(last.clone());
        // The same field, however named (a missing field's is without its
        // array index: `axis.values` for `axis[0].values`).
        let same = |f: &str| f == last || (!f.contains('[') && unindexed(f) == unindexed(&last));
        let mut next = if had {
            match next_error(&table) {
                Some(e) => e,
                None => break,
            }
        } else {
            last_err.clone()
        };
        if same(&next.field) {
            // An enum's first variant, then a value of each type.
            let variant = first_variant(&last_err.message).map(toml::Value::String);
            for v in variant.iter().chain(&stand_ins) {
                if !set_path(&mut table, &last, Some(v.clone())) {
                    break 'errors;
                }
                match next_error(&table) {
                    None => break 'errors,
                    Some(e) if !same(&e.field) => {
                        next = e;
                        break;
                    }
                    Some(_) => {}
                }
            }
            if same(&next.field) {
                break;
            }
        }
        if removed.contains(&next.field) {
            break;
        }
        // Its place in the file as written (a missing field's: its table's).
        let parent = next.field.rsplit_once('.').map(|(t, _)| t);
        (next.line, next.column) = match map
            .span_of(&next.field)
            .or_else(|| parent.and_then(|t| map.span_of(t)))
        {
            Some(sp) => {
                let (l, c) = map.line_col(sp.start);
                (Some(l), Some(c))
            }
            None => (None, None),
        };
        errors.0.push(next);
    }
    // An error inside a value already in error (a table written as an array
    // of tables) is moot.
    let whole: Vec<String> = errors.0.iter().map(|e| e.field.clone()).collect();
    errors.0.retain(|e| {
        !whole.iter().any(|w| {
            e.field.len() > w.len()
                && e.field.starts_with(w.as_str())
                && matches!(e.field.as_bytes()[w.len()], b'.' | b'[')
        })
    });
    errors.0.sort_by_key(|e| e.line.unwrap_or(usize::MAX));
    errors
}

/// The first variant an "unknown variant" message offers (`expected one of
/// `off`, `ideal`` or `expected `a` or `b``).
fn first_variant(msg: &str) -> Option<String> {
    let rest = &msg[msg.find("unknown variant")?..];
    let rest = &rest[rest.find("expected ")? + 9..];
    let start = rest.find('`')? + 1;
    let len = rest[start..].find('`')?;
    Some(rest[start..start + len].to_string())
}

/// A dotted path without its array indices.
fn unindexed(path: &str) -> String {
    let parts: Vec<&str> = path.split('.').map(|p| split_index(p).0).collect();
    parts.join(".")
}

/// Takes the value at a dotted path (`axis[1].field`: an element of an array
/// of tables) out of `table`, or puts `value` there; whether the path's table
/// was there (and, taking out, its value).
fn set_path(table: &mut toml::Table, path: &str, value: Option<toml::Value>) -> bool {
    if path.starts_with('(') {
        return false;
    }
    let parts: Vec<&str> = path.split('.').collect();
    let mut t = table;
    for part in &parts[..parts.len() - 1] {
        let (name, index) = split_index(part);
        let v = match (t.get_mut(name), index) {
            (Some(v), None) => v,
            (Some(toml::Value::Array(a)), Some(i)) => match a.get_mut(i) {
                Some(v) => v,
                None => return false,
            },
            _ => return false,
        };
        match v.as_table_mut() {
            Some(sub) => t = sub,
            None => return false,
        }
    }
    let key = parts[parts.len() - 1];
    if key.contains('[') {
        return false;
    }
    match value {
        None => t.remove(key).is_some(),
        Some(v) => {
            t.insert(key.to_string(), v);
            true
        }
    }
}
