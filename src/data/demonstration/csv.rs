//! Reading and writing demonstration CSV: a header of `name[unit]` fields (any order, extra
//! columns ignored), then one row per sample; `#` starts a comment line. Every fault names
//! the file, the row (line number) and the column.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::columns::{self, Column, Quantity};
use super::{GazeTarget, Recording, Sample, Segment, Trial};
use crate::types::UnknownName;

/// What can be wrong with a demonstration file.
#[derive(Debug, thiserror::Error)]
pub enum DemonstrationError {
    #[error("{file}: {source}")]
    Io {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}: no header row (the first line must name the columns, e.g. `trial,t[s],segment,…`)")]
    NoHeader { file: PathBuf },
    #[error("{file}: missing column(s) {missing} (docs/demonstration_format.md)")]
    MissingColumns { file: PathBuf, missing: String },
    #[error("{file}, header, column {column}: {reason}")]
    Header { file: PathBuf, column: String, reason: String },
    #[error("{file}, row {row}, column {column}: {reason}")]
    Value { file: PathBuf, row: usize, column: String, reason: String },
    #[error("{file}: no data rows")]
    Empty { file: PathBuf },
}

/// Where each format column sits in a file and the factor to its canonical unit.
struct Layout {
    index: Vec<(Column, usize, f64)>,
}

impl Layout {
    fn from_header(line: &str, file: &Path) -> Result<Self, DemonstrationError> {
        let fields: Vec<&str> = line.split(',').collect();
        let mut index = Vec::new();
        let mut missing = Vec::new();
        for c in columns::all() {
            let found = fields.iter().enumerate().find(|(_, f)| columns::split_header(f).0 == c.name);
            let Some((i, field)) = found else {
                missing.push(columns::header_field(&c));
                continue;
            };
            let (_, unit) = columns::split_header(field);
            let header =
                |reason: String| DemonstrationError::Header { file: file.into(), column: c.name.into(), reason };
            let factor = match (c.quantity, unit) {
                (Quantity::Label, None) => 1.0,
                (Quantity::Label, Some(u)) => return Err(header(format!("a label column has no unit, got [{u}]"))),
                (q, None) => {
                    return Err(header(format!(
                        "no unit: write {}[{}] (or another unit of the kind)",
                        c.name,
                        q.canonical()
                    )))
                }
                (q, Some(u)) => q.factor(u).ok_or_else(|| {
                    header(format!("unit [{u}] is not one of a {:?} (canonical [{}])", q, q.canonical()))
                })?,
            };
            index.push((c, i, factor));
        }
        if !missing.is_empty() {
            return Err(DemonstrationError::MissingColumns { file: file.into(), missing: missing.join(", ") });
        }
        Ok(Layout { index })
    }

    fn field<'a>(&self, fields: &[&'a str], name: &str) -> (&'a str, f64, Column) {
        let (c, i, f) =
            self.index.iter().find(|(c, _, _)| c.name == name).copied().expect("every column is in the layout");
        (fields.get(i).copied().unwrap_or("").trim(), f, c)
    }
}

/// Parses demonstration CSV text; `file` names it in errors.
pub fn parse_recording(text: &str, file: &Path) -> Result<Recording, DemonstrationError> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines.next().ok_or_else(|| DemonstrationError::NoHeader { file: file.into() })?;
    if header.split(',').next().map(|f| f.trim().parse::<f64>().is_ok()).unwrap_or(false) {
        return Err(DemonstrationError::NoHeader { file: file.into() });
    }
    let layout = Layout::from_header(header, file)?;
    let mut trials: Vec<Trial> = Vec::new();
    for (lineno, line) in lines {
        let row = lineno + 1;
        let fields: Vec<&str> = line.split(',').collect();
        let value_err = |column: &str, reason: String| DemonstrationError::Value {
            file: file.into(),
            row,
            column: column.into(),
            reason,
        };
        let number = |name: &str| -> Result<Option<f64>, DemonstrationError> {
            let (text, factor, c) = layout.field(&fields, name);
            if text.is_empty() {
                return if c.optional { Ok(None) } else { Err(value_err(name, "empty".into())) };
            }
            let v: f64 = text.parse().map_err(|_| value_err(name, format!("`{text}` is not a number")))?;
            if !v.is_finite() {
                return Err(value_err(name, format!("`{text}` is not a finite number")));
            }
            let v = v * factor;
            let limit = c.quantity.plausible_limit();
            if v.abs() > limit {
                return Err(value_err(
                    name,
                    format!(
                        "{v} {} is beyond the plausible {limit} {}: are the numbers in the header's unit?",
                        c.quantity.canonical(),
                        c.quantity.canonical()
                    ),
                ));
            }
            Ok(Some(v))
        };
        let required = |name: &str| number(name).and_then(|v| v.ok_or_else(|| value_err(name, "empty".into())));
        let array = |cols: &[Column]| -> Result<Vec<f64>, DemonstrationError> {
            cols.iter().map(|c| required(c.name)).collect()
        };
        let label = |name: &str| layout.field(&fields, name).0;
        let trial_name = label(columns::TRIAL.name);
        if trial_name.is_empty() {
            return Err(value_err(columns::TRIAL.name, "empty".into()));
        }
        let segment: Segment = label(columns::SEGMENT.name)
            .parse()
            .map_err(|e: UnknownName| value_err(columns::SEGMENT.name, e.to_string()))?;
        let gaze_target: GazeTarget = label(columns::GAZE_TARGET.name)
            .parse()
            .map_err(|e: UnknownName| value_err(columns::GAZE_TARGET.name, e.to_string()))?;
        let t = required(columns::TIME.name)?;
        let obstacle: Vec<Option<f64>> = columns::OBSTACLE.iter().map(|c| number(c.name)).collect::<Result<_, _>>()?;
        let obstacle = match obstacle.as_slice() {
            [Some(x), Some(y), Some(z)] => Some([*x, *y, *z]),
            [None, None, None] => None,
            _ => return Err(value_err("obstacle_x", "obstacle_x/y/z must be all given or all empty".into())),
        };
        let sample = Sample {
            t,
            segment,
            gaze_target,
            gaze: to_array(array(&columns::GAZE)?),
            palm: to_array(array(&columns::PALM)?),
            hand: to_array(array(&columns::hand())?),
            posture: to_array(array(&columns::POSTURE)?),
            target: to_array(array(&columns::TARGET)?),
            obstacle,
        };
        match trials.last_mut() {
            Some(trial) if trial.name == trial_name => {
                let previous = trial.samples.last().map(|s| s.t).unwrap_or(f64::NEG_INFINITY);
                if !(t > previous) {
                    return Err(value_err(
                        columns::TIME.name,
                        format!("time {t} s is not after the previous row's {previous} s"),
                    ));
                }
                trial.samples.push(sample);
            }
            _ => {
                if trials.iter().any(|tr| tr.name == trial_name) {
                    return Err(value_err(
                        columns::TRIAL.name,
                        format!("rows of trial `{trial_name}` are not contiguous"),
                    ));
                }
                trials.push(Trial { name: trial_name.to_string(), samples: vec![sample] });
            }
        }
    }
    if trials.is_empty() {
        return Err(DemonstrationError::Empty { file: file.into() });
    }
    Ok(Recording { source: file.display().to_string(), trials })
}

fn to_array<const N: usize>(v: Vec<f64>) -> [f64; N] {
    let mut out = [0.0; N];
    out.copy_from_slice(&v[..N]);
    out
}

/// Reads one demonstration file.
pub fn read_recording(path: &Path) -> Result<Recording, DemonstrationError> {
    let text = std::fs::read_to_string(path).map_err(|source| DemonstrationError::Io { file: path.into(), source })?;
    parse_recording(&text, path)
}

/// Reads several files (or every `*.csv` of a directory) into one recording.
pub fn read_recordings(paths: &[PathBuf]) -> Result<Recording, DemonstrationError> {
    let mut files = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut inside: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|source| DemonstrationError::Io { file: p.clone(), source })?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|e| e == "csv"))
                .collect();
            inside.sort();
            files.extend(inside);
        } else {
            files.push(p.clone());
        }
    }
    let mut all = Recording::default();
    for f in &files {
        all.extend(read_recording(f)?);
    }
    if all.trials.is_empty() {
        let file = paths.first().cloned().unwrap_or_default();
        return Err(DemonstrationError::Empty { file });
    }
    Ok(all)
}

/// The CSV text of a recording, canonical units.
pub fn format_recording(recording: &Recording) -> String {
    let cols = columns::all();
    let mut out = String::new();
    let header: Vec<String> = cols.iter().map(columns::header_field).collect();
    out.push_str(&header.join(","));
    out.push('\n');
    for trial in &recording.trials {
        for s in &trial.samples {
            let _ = write!(out, "{},{:.6},{},{}", trial.name, s.t, s.segment, s.gaze_target);
            let numbers = s.gaze.iter().chain(&s.palm).chain(&s.hand).chain(&s.posture).chain(&s.target);
            for v in numbers {
                let _ = write!(out, ",{v:.6}");
            }
            match s.obstacle {
                Some(o) => {
                    for v in o {
                        let _ = write!(out, ",{v:.6}");
                    }
                }
                None => out.push_str(",,,"),
            }
            out.push('\n');
        }
    }
    out
}

/// Writes a recording (temporary file, then rename: never a half-written file).
pub fn write_recording(recording: &Recording, path: &Path) -> Result<(), DemonstrationError> {
    let io = |source| DemonstrationError::Io { file: path.into(), source };
    let tmp = path.with_extension("csv.partial");
    std::fs::write(&tmp, format_recording(recording)).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64) -> Sample {
        Sample {
            t,
            segment: Segment::Target,
            gaze_target: GazeTarget::Target,
            gaze: [3.0, -2.0],
            palm: [-0.2, 0.1, 0.05],
            hand: [0.1; 9],
            posture: [0.0, 0.1, 0.4, -0.3],
            target: [-0.27, 0.0, 0.0],
            obstacle: None,
        }
    }

    fn text() -> String {
        let rec = Recording {
            source: "x".into(),
            trials: vec![Trial { name: "s1_t1".into(), samples: vec![sample(0.0), sample(0.01), sample(0.02)] }],
        };
        format_recording(&rec)
    }

    fn err(text: &str) -> String {
        parse_recording(text, Path::new("demo.csv")).unwrap_err().to_string()
    }

    #[test]
    fn a_written_recording_reads_back_the_same() {
        let rec = parse_recording(&text(), Path::new("demo.csv")).unwrap();
        assert_eq!(rec.trials.len(), 1);
        assert_eq!(rec.trials[0].samples.len(), 3);
        let s = rec.trials[0].samples[1];
        assert!((s.t - 0.01).abs() < 1e-12 && s.palm == [-0.2, 0.1, 0.05] && s.obstacle.is_none());
    }

    #[test]
    fn millimetres_and_degrees_are_converted() {
        let t = text().replace("palm_x[m]", "palm_x[mm]").replace("torso_pitch[rad]", "torso_pitch[deg]");
        let t = t.replace(",-0.200000,", ",-200,");
        let rec = parse_recording(&t, Path::new("demo.csv")).unwrap();
        assert!((rec.trials[0].samples[0].palm[0] + 0.2).abs() < 1e-12);
    }

    #[test]
    fn a_missing_column_is_named() {
        let t = text().replace("r_thumb_oppose[rad]", "r_thumb_opp[rad]");
        let e = err(&t);
        assert!(e.contains("demo.csv") && e.contains("missing column(s) r_thumb_oppose[rad]"), "{e}");
    }

    #[test]
    fn nan_names_file_row_and_column() {
        let mut lines: Vec<String> = text().lines().map(String::from).collect();
        lines[2] = lines[2].replacen("0.050000", "NaN", 1);
        let e = err(&lines.join("\n"));
        assert!(e.contains("demo.csv, row 3, column palm_z") && e.contains("not a finite number"), "{e}");
    }

    #[test]
    fn time_going_back_names_the_row() {
        let mut lines: Vec<String> = text().lines().map(String::from).collect();
        lines[3] = lines[3].replacen("0.020000", "0.005000", 1);
        let e = err(&lines.join("\n"));
        assert!(e.contains("row 4, column t") && e.contains("not after"), "{e}");
    }

    #[test]
    fn numbers_that_disagree_with_their_unit_are_refused() {
        // millimetres written under a header that says metres
        let t = text().replacen(",-0.200000,", ",-200,", 1);
        let e = err(&t);
        assert!(e.contains("row 2, column palm_x") && e.contains("plausible"), "{e}");
        let e = err(&text().replace("palm_y[m]", "palm_y[deg]"));
        assert!(e.contains("column palm_y") && e.contains("[deg]"), "{e}");
        let e = err(&text().replace("palm_y[m]", "palm_y"));
        assert!(e.contains("no unit"), "{e}");
    }

    #[test]
    fn bad_labels_and_half_obstacles_are_refused() {
        let e = err(&text().replacen(",target,target,", ",grasp,target,", 1));
        assert!(e.contains("column segment") && e.contains("`grasp`"), "{e}");
        let mut lines: Vec<String> = text().lines().map(String::from).collect();
        lines[1] = lines[1].replace(",,,", ",0.1,,");
        let e = err(&lines.join("\n"));
        assert!(e.contains("all given or all empty"), "{e}");
        assert!(err("").contains("no header"));
        assert!(err("1,2,3\n").contains("no header"));
    }
}
