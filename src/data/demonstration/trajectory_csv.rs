//! Demonstration files in CSV: one row per sample, columns `demo, t, x1 … xd`.
//! An optional header row (first field not a number) is skipped; `#` starts a
//! comment line. Rows of one demo must be contiguous.

use std::path::Path;

use crate::data::demonstration::trajectory::{Demo, DemoSet};
use crate::ds::error::{CdsError, Result};

/// Parses CSV text (`origin` names it in errors).
pub fn parse_demo_csv(text: &str, origin: &str) -> Result<DemoSet> {
    let mut dim: Option<usize> = None;
    let mut demos: Vec<(String, Demo)> = Vec::new();
    for (lineno, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields[0].parse::<f64>().is_err() && demos.is_empty() && dim.is_none() {
            continue; // header
        }
        let err = |message: String| CdsError::Parse {
            path: origin.into(),
            message: format!("line {}: {message}", lineno + 1),
        };
        if fields.len() < 3 {
            return Err(err(format!("expected demo, t and at least one state column, got {} fields", fields.len())));
        }
        let d = fields.len() - 2;
        match dim {
            None => dim = Some(d),
            Some(expected) if expected != d => {
                return Err(CdsError::Dimension {
                    what: format!("{origin}: line {} state columns", lineno + 1),
                    expected,
                    got: d,
                })
            }
            _ => {}
        }
        let nums: std::result::Result<Vec<f64>, _> = fields[1..].iter().map(|f| f.parse::<f64>()).collect();
        let nums = nums.map_err(|e| err(format!("not a number ({e})")))?;
        let key = fields[0].to_string();
        if demos.last().map(|(k, _)| k != &key).unwrap_or(true) {
            if demos.iter().any(|(k, _)| k == &key) {
                return Err(err(format!("rows of demo {key} are not contiguous")));
            }
            demos.push((key, Demo { t: Vec::new(), x: Vec::new() }));
        }
        if let Some((_, demo)) = demos.last_mut() {
            demo.t.push(nums[0]);
            demo.x.extend_from_slice(&nums[1..]);
        }
    }
    let dim = dim.ok_or_else(|| CdsError::TooFewPoints {
        what: origin.into(),
        got: 0,
        needed: 3,
        reason: "no data rows".into(),
    })?;
    DemoSet::new(dim, demos.into_iter().map(|(_, d)| d).collect(), origin)
}

/// Reads one demonstration CSV file.
pub fn read_demo_csv(path: &Path) -> Result<DemoSet> {
    let text = std::fs::read_to_string(path).map_err(|source| CdsError::Io { path: path.into(), source })?;
    parse_demo_csv(&text, &path.display().to_string())
}

/// Reads several files into one set; all must have the same dimension.
pub fn read_demo_files(paths: &[impl AsRef<Path>]) -> Result<DemoSet> {
    let mut all: Option<DemoSet> = None;
    for p in paths {
        let p = p.as_ref();
        let set = if p.extension().and_then(|e| e.to_str()) == Some("mat") {
            return Err(CdsError::Parse {
                path: p.into(),
                message: "LASA .mat files (MATLAB v5 cell arrays of structs) are read through the converter: \
                          .venv/bin/python tests/peers/lasa_to_csv.py --out <dir>, then pass <dir>/<Shape>.csv"
                    .into(),
            });
        } else {
            read_demo_csv(p)?
        };
        all = Some(match all {
            None => set,
            Some(mut acc) => {
                if acc.dim != set.dim {
                    return Err(CdsError::Dimension {
                        what: format!("{}: state dimension", p.display()),
                        expected: acc.dim,
                        got: set.dim,
                    });
                }
                acc.demos.extend(set.demos);
                acc.source = format!("{}, {}", acc.source, set.source);
                acc
            }
        });
    }
    all.ok_or_else(|| CdsError::InvalidArgument { name: "--demos".into(), reason: "no files given".into() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_header_comments_and_two_demos() {
        let text = "demo,t,x,y\n# comment\n0,0,1,2\n0,0.1,0.5,1\n0,0.2,0,0\n1,0,-1,2\n1,0.1,-0.5,1\n1,0.2,0,0\n";
        let set = parse_demo_csv(text, "a.csv").unwrap();
        assert_eq!(set.dim, 2);
        assert_eq!(set.demos.len(), 2);
        assert_eq!(set.demos[1].x, vec![-1.0, 2.0, -0.5, 1.0, 0.0, 0.0]);
    }

    #[test]
    fn errors_name_file_and_line() {
        let bad_num = "0,0,1,2\n0,0.1,abc,1\n";
        let e = parse_demo_csv(bad_num, "a.csv").unwrap_err().to_string();
        assert!(e.contains("a.csv") && e.contains("line 2"), "{e}");
        let ragged = "0,0,1,2\n0,0.1,1\n";
        let e = parse_demo_csv(ragged, "b.csv").unwrap_err().to_string();
        assert!(e.contains("b.csv") && e.contains("line 2"), "{e}");
        let split = "0,0,1\n0,1,1\n0,2,1\n1,0,1\n1,1,2\n1,2,3\n0,3,1\n";
        assert!(parse_demo_csv(split, "c.csv").unwrap_err().to_string().contains("contiguous"));
        let nan = "0,0,1\n0,1,NaN\n0,2,0\n";
        assert!(matches!(parse_demo_csv(nan, "d.csv"), Err(CdsError::NonFinite { .. })));
    }
}
