//! `cargo xtask bench`: runs the criterion benchmarks and rewrites the measured column of the
//! table in docs/performance.md for every row whose command names a benchmark.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// Median times by benchmark name, from criterion's output.
fn parse(output: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut last_name = String::new();
    for line in output.lines() {
        let trimmed = line.trim();
        if let Some(pos) = trimmed.find("time:") {
            let name = trimmed[..pos].trim();
            let name = if name.is_empty() {
                last_name.clone()
            } else {
                name.to_string()
            };
            // time:   [low median high]
            let inner = trimmed[pos + 5..]
                .trim()
                .trim_start_matches('[')
                .trim_end_matches(']');
            let parts: Vec<&str> = inner.split_whitespace().collect();
            if parts.len() >= 4 {
                out.insert(name, format!("{} {}", parts[2], parts[3]));
            }
        } else if !trimmed.is_empty() && !trimmed.contains(' ') {
            last_name = trimmed.to_string();
        } else if let Some(n) = trimmed.strip_prefix("Benchmarking ") {
            last_name = n.split(':').next().unwrap_or("").trim().to_string();
        }
    }
    out
}

/// The result whose name is the filter, or ends with `/filter`, or else contains it (criterion's
/// own filter is a substring match; the exact names come first so that `figure_9` rows are not
/// read from another group's `figure_9_...`).
fn best_match<'a>(results: &'a BTreeMap<String, String>, filter: &str) -> Option<&'a String> {
    results
        .iter()
        .find(|(n, _)| *n == filter || n.ends_with(&format!("/{filter}")))
        .or_else(|| results.iter().find(|(n, _)| n.contains(filter)))
        .map(|(_, t)| t)
}

pub(crate) fn run(root: &Path) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    // Every criterion target: crates/NAME/benches/BENCH.rs (the libraries' own test harnesses
    // do not take criterion's options).
    let mut targets = Vec::new();
    let crates = std::fs::read_dir(root.join("crates")).map_err(|e| format!("crates/: {e}"))?;
    for c in crates.flatten() {
        let Ok(benches) = std::fs::read_dir(c.path().join("benches")) else {
            continue;
        };
        for b in benches.flatten() {
            let path = b.path();
            if path.extension().is_some_and(|e| e == "rs")
                && let Some(stem) = path.file_stem()
            {
                targets.push((
                    c.file_name().to_string_lossy().into_owned(),
                    stem.to_string_lossy().into_owned(),
                ));
            }
        }
    }
    targets.sort();
    let mut stdout = String::new();
    for (krate, bench) in &targets {
        eprintln!("xtask bench: cargo bench -p {krate} --bench {bench}");
        let out = Command::new(&cargo)
            .current_dir(root)
            .args([
                "bench",
                "-p",
                krate,
                "--bench",
                bench,
                "--",
                "--warm-up-time",
                "1",
                "--measurement-time",
                "3",
            ])
            .output()
            .map_err(|e| format!("cannot run cargo bench: {e}"))?;
        if !out.status.success() {
            return Err(format!(
                "cargo bench -p {krate} --bench {bench} failed:\n{}",
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        stdout.push_str(&String::from_utf8_lossy(&out.stdout));
    }
    let results = parse(&stdout);
    let path = root.join("docs/performance.md");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut changed = 0;
    let lines: Vec<String> = text
        .lines()
        .map(|line| {
            let cells: Vec<&str> = line.split('|').collect();
            // | what | target | measured | command |
            if cells.len() == 6
                && cells[4].contains("cargo bench")
                && let Some(filter) = cells[4].trim().trim_matches('`').split(" -- ").nth(1)
                && let Some(t) = best_match(&results, filter.trim())
            {
                changed += 1;
                let mut c: Vec<String> = cells.iter().map(|s| s.to_string()).collect();
                c[3] = format!(" {t} ");
                return c.join("|");
            }
            line.to_string()
        })
        .collect();
    std::fs::write(&path, lines.join("\n") + "\n")
        .map_err(|e| format!("{}: {e}", path.display()))?;
    eprintln!(
        "xtask bench: {changed} rows of docs/performance.md updated from {} benchmarks",
        results.len()
    );
    for (name, t) in &results {
        println!("{name:<50} {t}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn parses_criterion_output() {
        let text = "fk_only_7dof            time:   [137.44 ns 139.56 ns 142.29 ns]\njacobian_derivatives_7dof_all_k\n                        time:   [371.79 ns 375.32 ns 379.55 ns]\n";
        let r = super::parse(text);
        assert_eq!(r["fk_only_7dof"], "139.56 ns");
        assert_eq!(r["jacobian_derivatives_7dof_all_k"], "375.32 ns");
        let mut m = super::BTreeMap::new();
        m.insert(
            "large/figure_9_trace_and_regions".to_string(),
            "1 s".to_string(),
        );
        m.insert("trace/figure_9_all_curves".to_string(), "2 ms".to_string());
        assert_eq!(
            super::best_match(&m, "figure_9_all_curves").map(String::as_str),
            Some("2 ms")
        );
        assert_eq!(
            super::best_match(&m, "figure_9_trace_and_regions").map(String::as_str),
            Some("1 s")
        );
    }
}
