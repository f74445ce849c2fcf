//! Golden files: the numbers a figure produced last time it was blessed, compared with
//! tolerances, rewritten by `--bless` with a list of what changed.

use serde_json::Value;
use std::path::Path;

/// Compares `new` with the golden file at `path`; returns the differences (empty when equal
/// within tolerances). With `bless`, writes `new` and returns the differences as information.
pub(crate) fn check(path: &Path, new: &Value, bless: bool) -> Result<Vec<String>, String> {
    let old = std::fs::read_to_string(path)
        .ok()
        .and_then(|t| serde_json::from_str::<Value>(&t).ok());
    let diffs = match &old {
        Some(o) => compare(o, new, ""),
        None => vec![format!("no golden file {} yet", path.display())],
    };
    if bless {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        let text = serde_json::to_string_pretty(new).map_err(|e| e.to_string())?;
        std::fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(diffs)
}

/// Numbers are compared with the tolerance given next to them: an object `{"value": x, "tol": t}`
/// matches a new value within `t` (relative to the larger magnitude, absolute below 1); strings
/// of digits (map rows) are compared cell by cell, and differences counted.
fn compare(old: &Value, new: &Value, at: &str) -> Vec<String> {
    match (old, new) {
        (Value::Object(o), Value::Object(n))
            if o.contains_key("value") && o.contains_key("tol") =>
        {
            let (a, b) = (
                o["value"].as_f64().unwrap_or(f64::NAN),
                n["value"].as_f64().unwrap_or(f64::NAN),
            );
            let tol = o["tol"].as_f64().unwrap_or(0.0);
            let scale = a.abs().max(b.abs()).max(1.0);
            if (a - b).abs() <= tol * scale {
                vec![]
            } else {
                vec![format!("{at}: {a} -> {b} (tolerance {tol})")]
            }
        }
        (Value::Object(o), Value::Object(n)) => {
            let mut d = Vec::new();
            for (k, v) in o {
                match n.get(k) {
                    Some(w) => d.extend(compare(v, w, &format!("{at}.{k}"))),
                    None => d.push(format!("{at}.{k}: removed")),
                }
            }
            for k in n.keys().filter(|k| !o.contains_key(*k)) {
                d.push(format!("{at}.{k}: added"));
            }
            d
        }
        (Value::Array(o), Value::Array(n)) => {
            if o.len() != n.len() {
                return vec![format!("{at}: {} entries -> {}", o.len(), n.len())];
            }
            // Rows of digits: count differing cells.
            if o.iter().all(|v| v.is_string()) && n.iter().all(|v| v.is_string()) {
                let cells: usize = o
                    .iter()
                    .zip(n)
                    .map(|(a, b)| {
                        let (a, b) = (a.as_str().unwrap_or(""), b.as_str().unwrap_or(""));
                        a.chars().zip(b.chars()).filter(|(x, y)| x != y).count()
                            + a.len().abs_diff(b.len())
                    })
                    .sum();
                // A map may move by a cell or two at its boundaries between platforms (the last
                // bits of a root): up to one cell in a thousand passes.
                let total: usize = o.iter().map(|a| a.as_str().map_or(0, str::len)).sum();
                return if cells * 1000 <= total {
                    vec![]
                } else {
                    vec![format!("{at}: {cells} of {total} cells changed")]
                };
            }
            o.iter()
                .zip(n)
                .enumerate()
                .flat_map(|(i, (a, b))| compare(a, b, &format!("{at}[{i}]")))
                .collect()
        }
        (a, b) if a == b => vec![],
        (a, b) => vec![format!("{at}: {a} -> {b}")],
    }
}

/// A number with its tolerance, for golden files.
pub(crate) fn approx(value: f64, tol: f64) -> Value {
    serde_json::json!({ "value": value, "tol": tol })
}
