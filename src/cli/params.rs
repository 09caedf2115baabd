//! `cds_reach params`: the nodes' parameter files, written from their parameter specs (the
//! one truth of every default).

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Subcommand;

use crate::nodes::suite;
use crate::ros::param_yaml::parse_for_node;

#[derive(Debug, Subcommand)]
pub enum ParamsCommand {
    /// Writes `<dir>/<node>.yaml` for each of the eight nodes, every parameter at its default.
    Write {
        /// Folder to write to (the shipped files: config/).
        #[arg(long, default_value = "config")]
        dir: PathBuf,
    },
    /// Checks that `<dir>/<node>.yaml` is what `params write` writes, for each node; names
    /// each file, key and both values that differ.
    Check {
        #[arg(long, default_value = "config")]
        dir: PathBuf,
    },
    /// Prints one node's parameter file.
    Show {
        /// The node's name (icub_sim, vision_segmentation, forward_planner, gaze_ds, ...).
        node: String,
    },
}

pub fn run(c: ParamsCommand) -> anyhow::Result<()> {
    match c {
        ParamsCommand::Write { dir } => write_all(&dir).map(|written| {
            for file in written {
                println!("{}", file.display());
            }
        }),
        ParamsCommand::Check { dir } => {
            let differences = check_all(&dir)?;
            anyhow::ensure!(
                differences.is_empty(),
                "{} (`cds_reach params write --dir {}` writes them from the specs)",
                differences.join("\n"),
                dir.display()
            );
            println!("the {} parameter files in {} are what the specs write", suite().len(), dir.display());
            Ok(())
        }
        ParamsCommand::Show { node } => {
            print!("{}", params_file(&node)?);
            Ok(())
        }
    }
}

/// The parameter file of `node`, as `params write` writes it.
pub fn params_file(node: &str) -> anyhow::Result<String> {
    let nodes = suite();
    let known: Vec<&str> = nodes.iter().map(|n| n.name).collect();
    let n = nodes
        .iter()
        .find(|n| n.name == node)
        .with_context(|| format!("unknown node `{node}` (the suite's: {})", known.join(", ")))?;
    Ok(n.params_file_text())
}

/// Writes every node's file into `dir`; the files written.
pub fn write_all(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    suite()
        .iter()
        .map(|n| {
            let file = dir.join(format!("{}.yaml", n.name));
            std::fs::write(&file, n.params_file_text()).with_context(|| format!("writing {}", file.display()))?;
            Ok(file)
        })
        .collect()
}

/// How each node's file in `dir` differs from what `params write` writes: one line per
/// key (file, key, the file's value and the spec's), or for the text alone.
pub fn check_all(dir: &Path) -> anyhow::Result<Vec<String>> {
    let mut differences = Vec::new();
    for n in suite() {
        let file = dir.join(format!("{}.yaml", n.name));
        let shipped = std::fs::read_to_string(&file).with_context(|| format!("reading {}", file.display()))?;
        let written = n.params_file_text();
        differences.extend(differences_of(&file, n.name, &shipped, &written)?);
    }
    Ok(differences)
}

/// The differences between a node's file `shipped` (at `file`) and the text `written` from
/// its specs.
pub fn differences_of(file: &Path, node: &str, shipped: &str, written: &str) -> anyhow::Result<Vec<String>> {
    let of_file = parse_for_node(shipped, file, "/", node)?;
    let of_specs = parse_for_node(written, Path::new("<specs>"), "/", node)?;
    let mut out = Vec::new();
    for (key, spec) in &of_specs {
        match of_file.iter().find(|(k, _)| k == key) {
            None => out.push(format!("{}: `{key}` is missing (the spec's default: {spec:?})", file.display())),
            Some((_, value)) if value != spec => {
                out.push(format!("{}: `{key}` is {value:?}, the spec's default {spec:?}", file.display()))
            }
            Some(_) => {}
        }
    }
    for (key, value) in &of_file {
        if !of_specs.iter().any(|(k, _)| k == key) {
            out.push(format!("{}: `{key}` ({value:?}) is no parameter of {node}", file.display()));
        }
    }
    if out.is_empty() && shipped != written {
        out.push(format!("{}: the values agree, the text (comments, order) does not", file.display()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_that_differs_from_the_specs_is_named_with_its_key_and_both_values() {
        let written = params_file("arm_ds").unwrap();
        let file = Path::new("config/arm_ds.yaml");
        assert!(differences_of(file, "arm_ds", &written, &written).unwrap().is_empty());
        let changed = written.replace("alpha: 1.0", "alpha: 2.0").replace("    use_sim_time: true\n", "    gain: 3\n");
        let said = differences_of(file, "arm_ds", &changed, &written).unwrap().join("\n");
        assert!(said.contains("config/arm_ds.yaml: `alpha` is Double(2.0), the spec's default Double(1.0)"), "{said}");
        assert!(
            said.contains("`use_sim_time` is missing") && said.contains("`gain` (Integer(3)) is no parameter"),
            "{said}"
        );
        let recommented = written.replacen("# ", "#  ", 1);
        let said = differences_of(file, "arm_ds", &recommented, &written).unwrap();
        assert_eq!(said.len(), 1, "{said:?}");
        assert!(said[0].contains("the text"), "{said:?}");
    }
}
