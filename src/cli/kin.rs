//! `kin` command line: forward and inverse kinematics of the iCub model, printing JSON.
//!
//! ```text
//! kin fk --chain right_arm --q 0,0,0,-0.5,0.5,0,0.8,0,0,0
//! kin fk --chain right_arm --q '{"r_elbow": 0.8, "r_shoulder_roll": 0.5}'   (others 0)
//! kin ik --target=-0.3,0.15,0.05 [--rest <values>] [--start <values>]
//! ```

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::{bail, Context};
use nalgebra::{Isometry3, Point3, SVector};
use serde::Serialize;

use super::values;
use crate::robot::error::{ensure_finite, KinError};
use crate::robot::icub::Icub;
use crate::robot::rest_posture::default_rest;
use crate::robot::{Chain, IkOutcome, IkSettings, IkSolver, NamedChain};

/// `kin` arguments.
#[derive(Debug, clap::Parser)]
#[command(name = "kin", about = "iCub kinematics (FK / IK) on urdf/icub.urdf, JSON output")]
pub struct KinArgs {
    /// URDF file (default: the package's urdf/icub.urdf or $CDS_REACH_URDF).
    #[arg(long, global = true)]
    pub urdf: Option<PathBuf>,
    #[command(subcommand)]
    pub command: KinCommand,
}

/// `kin` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum KinCommand {
    /// Forward kinematics of a named chain.
    Fk(FkArgs),
    /// Palm-position IK over torso + right arm with a rest posture.
    Ik(IkArgs),
}

#[derive(Debug, clap::Args)]
pub struct FkArgs {
    /// right_arm (torso + arm -> r_hand), left_arm, head, right_eye, left_eye.
    #[arg(long, default_value = "right_arm")]
    pub chain: String,
    /// Comma-separated values in chain order, or a JSON object {joint name: value}.
    #[arg(long, allow_hyphen_values = true, default_value = "")]
    pub q: String,
}

#[derive(Debug, clap::Args)]
pub struct IkArgs {
    /// Palm target x,y,z in metres, root frame.
    #[arg(long, allow_hyphen_values = true)]
    pub target: String,
    /// Rest posture (torso + right arm), comma values or JSON object; default: the iCub home
    /// posture of the arm with the torso upright.
    #[arg(long, allow_hyphen_values = true)]
    pub rest: Option<String>,
    /// Start posture (default: the rest posture).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Position tolerance (m).
    #[arg(long, default_value_t = 2e-4, value_parser = values::small_positive)]
    pub tolerance: f64,
}

/// Pose of a frame, as printed.
#[derive(Debug, Serialize)]
pub struct PoseJson {
    pub frame: String,
    pub base: String,
    pub position: [f64; 3],
    pub quaternion_wxyz: [f64; 4],
    pub rotation: [[f64; 3]; 3],
}

impl PoseJson {
    pub fn new(base: &str, frame: &str, pose: &Isometry3<f64>) -> Self {
        let t = pose.translation.vector;
        let q = pose.rotation;
        let r = q.to_rotation_matrix();
        let m = r.matrix();
        Self {
            frame: frame.to_string(),
            base: base.to_string(),
            position: [t.x, t.y, t.z],
            quaternion_wxyz: [q.w, q.i, q.j, q.k],
            rotation: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
        }
    }
}

/// Parses a configuration for `chain`: comma-separated values in chain order, or a JSON
/// object by joint name (joints not named keep `defaults`). Unknown names and NaN are errors.
pub fn parse_configuration(text: &str, chain: &Chain, defaults: &[f64]) -> Result<Vec<f64>, KinError> {
    let trimmed = text.trim();
    if defaults.len() != chain.dof() {
        return Err(KinError::WrongLength {
            what: format!("default configuration of chain {} -> {}", chain.base, chain.tip),
            expected: chain.dof(),
            got: defaults.len(),
        });
    }
    let mut q = defaults.to_vec();
    if trimmed.is_empty() {
        return Ok(q);
    }
    if trimmed.starts_with('{') {
        let map: BTreeMap<String, f64> = serde_json::from_str(trimmed).map_err(|e| KinError::BadInput {
            what: format!("joint configuration {trimmed}"),
            message: format!("not a JSON object of joint name -> number (NaN is refused): {e}"),
        })?;
        for (name, value) in map {
            let i = chain.index_of(&name)?;
            q[i] = ensure_finite(&format!("joint \"{name}\""), value)?;
        }
    } else {
        let values = parse_numbers(trimmed, "configuration")?;
        if values.len() != chain.dof() {
            return Err(KinError::WrongLength {
                what: format!("--q for chain {} -> {} ({})", chain.base, chain.tip, chain.active_names().join(",")),
                expected: chain.dof(),
                got: values.len(),
            });
        }
        for (i, v) in values.into_iter().enumerate() {
            q[i] = ensure_finite(&format!("joint \"{}\"", chain.active[i].name), v)?;
        }
    }
    Ok(q)
}

fn parse_numbers(text: &str, what: &str) -> Result<Vec<f64>, KinError> {
    text.split(',')
        .enumerate()
        .map(|(k, s)| {
            let v: f64 = s.trim().parse().map_err(|_| KinError::BadInput {
                what: format!("{what} entry #{k} \"{}\"", s.trim()),
                message: "not a number".to_string(),
            })?;
            ensure_finite(&format!("{what} entry #{k}"), v)
        })
        .collect()
}

fn load(urdf: &Option<PathBuf>) -> anyhow::Result<Icub> {
    let path = urdf.clone().unwrap_or_else(Icub::default_urdf_path);
    Ok(Icub::load(&path)?)
}

fn by_name(chain: &Chain, q: &[f64]) -> BTreeMap<String, f64> {
    chain.active.iter().zip(q).map(|(a, v)| (a.name.clone(), *v)).collect()
}

/// `kin fk`: prints the tip pose and the joints used.
pub fn run_fk(urdf: &Option<PathBuf>, args: &FkArgs) -> anyhow::Result<String> {
    let icub = load(urdf)?;
    let chain = icub.chain(args.chain.parse::<NamedChain>()?)?;
    let q = parse_configuration(&args.q, &chain, &vec![0.0; chain.dof()])?;
    let pose = chain.fk(&q)?;
    #[derive(Serialize)]
    struct Out {
        chain: String,
        pose: PoseJson,
        joints: BTreeMap<String, f64>,
    }
    let out = Out {
        chain: args.chain.clone(),
        pose: PoseJson::new(&chain.base, &chain.tip, &pose),
        joints: by_name(&chain, &q),
    };
    Ok(serde_json::to_string_pretty(&out)?)
}

/// `kin ik`: prints the outcome (reached / unreachable with the nearest point) and joints.
pub fn run_ik(urdf: &Option<PathBuf>, args: &IkArgs) -> anyhow::Result<String> {
    let icub = load(urdf)?;
    let chain = icub.chain(NamedChain::RightArm)?;
    let target_values = parse_numbers(&args.target, "--target")?;
    if target_values.len() != 3 {
        bail!("--target takes x,y,z (3 values), got {}", target_values.len());
    }
    ensure_finite("--tolerance", args.tolerance)?;
    let target = Point3::new(target_values[0], target_values[1], target_values[2]);
    let rest_default = default_rest();
    let rest = match &args.rest {
        Some(t) => parse_configuration(t, &chain, rest_default.as_slice()).context("--rest")?,
        None => rest_default.as_slice().to_vec(),
    };
    let start = match &args.start {
        Some(t) => parse_configuration(t, &chain, &rest).context("--start")?,
        None => rest.clone(),
    };
    let settings = IkSettings { tolerance: args.tolerance, ..IkSettings::default() };
    let solver = IkSolver::new(icub.right_reach_chain()?, settings);
    let t0 = std::time::Instant::now();
    let outcome = solver.solve(&target, &SVector::from_column_slice(&start), &SVector::from_column_slice(&rest));
    let micros = t0.elapsed().as_secs_f64() * 1e6;
    let q = outcome.q().as_slice().to_vec();
    let pose = chain.fk(&q)?;
    #[derive(Serialize)]
    struct Out {
        status: &'static str,
        target: [f64; 3],
        /// reached: position error; unreachable: distance of the nearest point found.
        error_m: f64,
        nearest: Option<[f64; 3]>,
        iterations: usize,
        solve_time_us: f64,
        pose: PoseJson,
        joints: BTreeMap<String, f64>,
    }
    let (status, error_m, nearest, iterations) = match &outcome {
        IkOutcome::Reached { error, iterations, .. } => ("reached", *error, None, *iterations),
        IkOutcome::Unreachable { nearest, distance, iterations, .. } => {
            ("unreachable", *distance, Some([nearest.x, nearest.y, nearest.z]), *iterations)
        }
    };
    let out = Out {
        status,
        target: [target.x, target.y, target.z],
        error_m,
        nearest,
        iterations,
        solve_time_us: micros,
        pose: PoseJson::new(&chain.base, &chain.tip, &pose),
        joints: by_name(&chain, &q),
    };
    Ok(serde_json::to_string_pretty(&out)?)
}

/// Runs a parsed `kin` command and returns its JSON.
pub fn run(args: &KinArgs) -> anyhow::Result<String> {
    match &args.command {
        KinCommand::Fk(a) => run_fk(&args.urdf, a),
        KinCommand::Ik(a) => run_ik(&args.urdf, a),
    }
}
