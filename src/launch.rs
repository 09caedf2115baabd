//! The suite's processes: the simulator, vision, the planner and the five CDS nodes, each
//! its own process on one ROS domain, started and stopped together (for `cds_reach demo`,
//! `launch_scripts/run_suite.sh`'s users and the integration tests).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::Context;

/// How to start the suite.
#[derive(Debug, Clone)]
pub struct SuiteOptions {
    /// Folder of the node binaries.
    pub bin_dir: PathBuf,
    pub scene: PathBuf,
    /// `ROS_DOMAIN_ID` of every process (None: inherited).
    pub domain: Option<u16>,
    /// The planner's margin (None: its parameter default).
    pub margin: Option<f64>,
    /// Each node's stdout and stderr go to `<log_dir>/<node>.log` (None: inherited).
    pub log_dir: Option<PathBuf>,
    /// Simulator real-time factor.
    pub real_time_factor: f64,
    /// Folder of the five CDS model files (None: each node's `model` parameter default,
    /// config/models/).
    pub models: Option<PathBuf>,
    /// More `--ros-args` of the planner (e.g. `-p`, `--params-file` of the user's own).
    pub planner_args: Vec<String>,
    /// More `--ros-args` of vision_segmentation.
    pub vision_args: Vec<String>,
    /// Every node under this namespace (`-r __ns:=…`), the simulator's `/clock` too
    /// (`<namespace>/clock`): two suites in one domain never hear each other.
    pub namespace: Option<String>,
}

impl SuiteOptions {
    /// The suite on `scene` as its file asks: the planner's margin the scene's
    /// `planner_margin` (None: the parameter's default), real time, the shipped models, the
    /// node binaries beside this program, output inherited.
    pub fn for_scene(scene: &Path) -> anyhow::Result<Self> {
        let loaded = crate::sim::scene::Scene::load(scene)?;
        Ok(SuiteOptions {
            bin_dir: sibling_bin_dir()?,
            scene: scene.to_path_buf(),
            domain: None,
            margin: loaded.planner_margin,
            log_dir: None,
            real_time_factor: 1.0,
            models: None,
            planner_args: Vec::new(),
            vision_args: Vec::new(),
            namespace: None,
        })
    }
}

/// The running processes; stopped (SIGINT, then kill) on [`Suite::stop`] or drop.
pub struct Suite {
    children: Vec<(&'static str, Child)>,
    /// The nodes that stayed silent past [`STARTUP_DEADLINE`] and were started again, once
    /// per restart.
    restarted: Vec<&'static str>,
}

/// The nodes in start order ([`crate::nodes::suite`]), each with its `--ros-args`: its
/// parameter file `config/<node>.yaml`, then what this run sets on top of it (the scene and
/// real-time factor of the simulator, the planner's margin, the model files).
pub fn nodes(opts: &SuiteOptions) -> Vec<(&'static str, Vec<String>)> {
    let p = |assignment: String| ["-p".to_string(), assignment];
    // a CDS node's model file in the model folder, when one is given
    let model_of = |node: &str| opts.models.as_ref().map(|dir| dir.join(format!("{node}.yaml")).display().to_string());
    crate::nodes::suite()
        .into_iter()
        .map(|node| {
            let mut args =
                vec!["--ros-args".to_string(), "--params-file".into(), node.params_file().display().to_string()];
            match node.name {
                "icub_sim" => {
                    args.extend(p(format!("scene:={}", opts.scene.display())));
                    args.extend(p(format!("real_time_factor:={}", opts.real_time_factor)));
                }
                "forward_planner" => {
                    if let Some(m) = opts.margin {
                        args.extend(p(format!("margin:={m}")));
                    }
                    // the planner predicts the reach with the models the CDS nodes run
                    let models =
                        [("gaze_model", "gaze_ds"), ("eye_arm_model", "eye_arm_coupling"), ("arm_model", "arm_ds")];
                    for (param, cds) in models {
                        if let Some(file) = model_of(cds) {
                            args.extend(p(format!("{param}:={file}")));
                        }
                    }
                    args.extend(opts.planner_args.iter().cloned());
                }
                "vision_segmentation" => args.extend(opts.vision_args.iter().cloned()),
                cds => {
                    if let Some(file) = model_of(cds) {
                        args.extend(p(format!("model:={file}")));
                    }
                    // the arm's rest-posture model comes from the same folder
                    if cds == "arm_ds" {
                        if let Some(file) = model_of("rest_posture") {
                            args.extend(p(format!("posture_model:={file}")));
                        }
                    }
                }
            }
            if let Some(ns) = &opts.namespace {
                let ns = ns.trim_end_matches('/');
                args.extend(["-r".to_string(), format!("__ns:={ns}"), "-r".into(), format!("/clock:={ns}/clock")]);
            }
            (node.name, args)
        })
        .collect()
}

/// Longest wait for a node to announce itself ("… started on domain …" in its log).
const STARTUP_DEADLINE: Duration = Duration::from_secs(10);
/// Starts of a node that stays silent before the suite gives up on it.
const STARTUP_ATTEMPTS: usize = 3;
/// Pause between two nodes when their logs cannot be watched.
const STAGGER: Duration = Duration::from_millis(150);

/// How often the node logging to `log` has announced itself (its `NodeShell` came up).
fn announcements(log: &Path) -> usize {
    std::fs::read_to_string(log).map_or(0, |t| t.matches(" started on domain ").count())
}

impl Suite {
    /// Starts every node, one after the other: with a log folder each node must announce
    /// itself before the next starts, and one that stays silent past the deadline is killed
    /// and started again (measured: about one suite start in ten had a node hang before its
    /// DDS participant came up when all eight started at once; the cause is not found yet).
    pub fn start(opts: &SuiteOptions) -> anyhow::Result<Suite> {
        if let Some(ns) = &opts.namespace {
            ros2_client::NodeName::new(ns, "probe")
                .map_err(|e| anyhow::anyhow!("namespace `{ns}` is not a valid ROS namespace: {e}"))?;
        }
        let mut suite = Suite { children: Vec::new(), restarted: Vec::new() };
        if let Some(d) = &opts.log_dir {
            std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
        }
        for (name, args) in nodes(opts) {
            let (child, attempts) = Self::start_node(opts, name, &args, false)?;
            suite.restarted.extend(std::iter::repeat_n(name, attempts - 1));
            suite.children.push((name, child));
        }
        Ok(suite)
    }

    /// The nodes that hung at their start and were started again (once per restart).
    pub fn restarted(&self) -> &[&'static str] {
        &self.restarted
    }

    /// Starts one node and waits for it to announce itself (see [`Suite::start`]); `again`:
    /// its log is appended to. Returns the child and the attempts it took.
    fn start_node(
        opts: &SuiteOptions,
        name: &'static str,
        args: &[String],
        again: bool,
    ) -> anyhow::Result<(Child, usize)> {
        let bin = opts.bin_dir.join(name);
        anyhow::ensure!(bin.exists(), "{} not found (cargo build --bins)", bin.display());
        let log = opts.log_dir.as_ref().map(|d| d.join(format!("{name}.log")));
        for attempt in 1..=STARTUP_ATTEMPTS {
            // an appended log holds the earlier announcements: counted before the start, as a
            // quick node announces itself at once
            let append = again || attempt > 1;
            let before = log.as_deref().filter(|_| append).map_or(0, announcements);
            let mut child = Self::spawn(&bin, args, opts.domain, log.as_deref(), append)?;
            let Some(log) = &log else {
                std::thread::sleep(STAGGER);
                return Ok((child, attempt));
            };
            let until = Instant::now() + STARTUP_DEADLINE;
            let up = loop {
                // announced, or exited (the caller sees that in `exited`)
                if announcements(log) > before || child.try_wait().ok().flatten().is_some() {
                    break true;
                }
                if Instant::now() >= until {
                    break false;
                }
                std::thread::sleep(Duration::from_millis(20));
            };
            if up {
                return Ok((child, attempt));
            }
            let _ = child.kill();
            let _ = child.wait();
            tracing::warn!("{name} did not start within {STARTUP_DEADLINE:?} (attempt {attempt}): restarted");
        }
        anyhow::bail!("{name} did not start in {STARTUP_ATTEMPTS} attempts")
    }

    /// Kills node `name` (as a crash would: SIGKILL), if this suite runs it.
    pub fn kill(&mut self, name: &str) {
        if let Some((_, c)) = self.children.iter_mut().find(|(n, _)| *n == name) {
            let _ = c.kill();
            let _ = c.wait();
        }
    }

    /// Starts node `name` again (after [`Suite::kill`], or one that died) with the arguments
    /// of `opts`, its log appended to; a running one is killed first.
    pub fn restart(&mut self, name: &str, opts: &SuiteOptions) -> anyhow::Result<()> {
        let (name, args) =
            nodes(opts).into_iter().find(|(n, _)| *n == name).with_context(|| format!("no node `{name}`"))?;
        self.kill(name);
        let (child, attempts) = Self::start_node(opts, name, &args, true)?;
        self.restarted.extend(std::iter::repeat_n(name, attempts - 1));
        match self.children.iter_mut().find(|(n, _)| *n == name) {
            Some(slot) => slot.1 = child,
            None => self.children.push((name, child)),
        }
        Ok(())
    }

    fn spawn(
        bin: &Path,
        args: &[String],
        domain: Option<u16>,
        log: Option<&Path>,
        append: bool,
    ) -> anyhow::Result<Child> {
        let mut cmd = Command::new(bin);
        cmd.args(args).stdin(Stdio::null());
        if let Some(d) = domain {
            cmd.env("ROS_DOMAIN_ID", d.to_string());
        }
        if let Some(log) = log {
            let file =
                std::fs::OpenOptions::new().create(true).write(true).append(append).truncate(!append).open(log)?;
            cmd.stdout(file.try_clone()?).stderr(file);
        }
        cmd.spawn().with_context(|| format!("starting {}", bin.display()))
    }

    /// The nodes that have exited, with their status.
    pub fn exited(&mut self) -> Vec<(&'static str, std::process::ExitStatus)> {
        self.children.iter_mut().filter_map(|(n, c)| c.try_wait().ok().flatten().map(|s| (*n, s))).collect()
    }

    /// SIGINT to every node, up to `grace` for them to end, then kill. Returns the nodes
    /// that had to be killed.
    pub fn stop(mut self, grace: Duration) -> Vec<&'static str> {
        for (_, c) in &self.children {
            let _ = Command::new("kill").args(["-INT", &c.id().to_string()]).status();
        }
        let until = Instant::now() + grace;
        let mut killed = Vec::new();
        for (name, c) in self.children.iter_mut() {
            while c.try_wait().ok().flatten().is_none() && Instant::now() < until {
                std::thread::sleep(Duration::from_millis(20));
            }
            if c.try_wait().ok().flatten().is_none() {
                let _ = c.kill();
                killed.push(*name);
            }
            let _ = c.wait();
        }
        self.children.clear();
        killed
    }
}

impl Drop for Suite {
    fn drop(&mut self) {
        for (_, c) in self.children.iter_mut() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// The folder of the running executable's sibling binaries (`target/<profile>/`), also
/// from a test binary in `target/<profile>/deps/`.
pub fn sibling_bin_dir() -> anyhow::Result<PathBuf> {
    let exe = std::env::current_exe()?;
    let dir = exe.parent().context("no folder of the executable")?;
    Ok(if dir.ends_with("deps") { dir.parent().unwrap_or(dir).to_path_buf() } else { dir.to_path_buf() })
}

/// Whether `dir` holds every node binary.
pub fn has_all_nodes(dir: &Path) -> bool {
    crate::nodes::suite().iter().all(|n| dir.join(n.name).exists())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_model_folder_reaches_the_cds_nodes_and_the_planners_prediction() {
        let opts = SuiteOptions {
            bin_dir: PathBuf::from("bin"),
            scene: PathBuf::from("scene.yaml"),
            domain: None,
            margin: None,
            log_dir: None,
            real_time_factor: 1.0,
            models: Some(PathBuf::from("learned")),
            planner_args: Vec::new(),
            vision_args: Vec::new(),
            namespace: None,
        };
        let args = |node: &str| nodes(&opts).into_iter().find(|(n, _)| *n == node).map(|(_, a)| a.join(" "));
        for node in ["gaze_ds", "eye_arm_coupling", "arm_ds", "arm_hand_coupling", "hand_ds"] {
            let a = args(node).expect("node");
            assert!(a.contains(&format!("model:=learned/{node}.yaml")), "{node}: {a}");
        }
        assert!(args("arm_ds").expect("arm_ds").contains("posture_model:=learned/rest_posture.yaml"));
        let planner = args("forward_planner").expect("planner");
        for p in [
            "gaze_model:=learned/gaze_ds.yaml",
            "eye_arm_model:=learned/eye_arm_coupling.yaml",
            "arm_model:=learned/arm_ds.yaml",
        ] {
            assert!(planner.contains(p), "{planner}");
        }
    }

    #[test]
    fn every_node_gets_its_parameter_file_and_the_scenes_margin_reaches_the_planner() {
        let scene = crate::paths::config_dir().join("scenes/human_obs4.yaml");
        let opts = SuiteOptions::for_scene(&scene).expect("scene");
        assert_eq!(opts.margin, Some(0.025), "human_obs4's planner_margin");
        let started = nodes(&opts);
        let names: Vec<&str> = started.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, crate::nodes::suite().iter().map(|n| n.name).collect::<Vec<_>>());
        for (node, args) in &started {
            let file = crate::paths::config_dir().join(format!("{node}.yaml")).display().to_string();
            let at = args.windows(2).position(|w| w[0] == "--params-file" && w[1] == file);
            assert_eq!(at, Some(1), "{node}: its parameter file first, before what the run sets: {args:?}");
        }
        let planner = &started.iter().find(|(n, _)| *n == "forward_planner").expect("planner").1;
        assert!(planner.join(" ").contains("-p margin:=0.025"), "{planner:?}");
    }
}
