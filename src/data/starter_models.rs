//! Hand-written but valid starter models: linear DS `ξ̇ = −k ξ` (SEDS form with `A = −k I`,
//! stable by construction) and couplings through the origin, `E[ξ_slave | Ψ] = c Ψ`, each a
//! single Gaussian. `cds_reach models starter` writes them; `train models --hand starter`
//! puts the hand's two (hand DS, arm→hand coupling) in a learned set in place of the learned
//! ones (the history of that choice: docs/results/loop.md).

use crate::robot::grasp::{HAND_GRASP, HAND_OPEN};
use nalgebra::{DMatrix, DVector};

use crate::data::model_file::{
    dynamics_state, CouplingSpec, FitObjective, GmmData, ModelFile, ModelKind, StateDefinition, StatePart,
    TrainingMetadata, FORMAT, VERSION,
};
use crate::ds::coupling::CouplingFn;
use crate::ds::error::Result;
use crate::ds::gmm::Gmm;

const TOOL: &str = concat!("cds_reach ", env!("CARGO_PKG_VERSION"), " (starter model)");

fn metadata(objective: FitObjective) -> TrainingMetadata {
    TrainingMetadata {
        data_source: "hand-written starter model (no demonstrations)".into(),
        k: 1,
        objective,
        tool: TOOL.into(),
        ..Default::default()
    }
}

/// `ξ̇ = −rate · ξ` in `dim` dimensions, states spread `scale` around the attractor 0:
/// one Gaussian over `[ξ; ξ̇]` with `Σ_ξξ = s² I`, `Σ_ξ̇ξ = −rate s² I`, so that GMR gives
/// exactly `−rate ξ` (eq. 5–6 with `A = Σ_ξ̇ξ Σ_ξξ⁻¹`).
pub fn linear_dynamics(name: &str, dim: usize, rate: f64, scale: f64, unit: &str) -> Result<ModelFile> {
    let s2 = scale * scale;
    let mut cov = DMatrix::zeros(2 * dim, 2 * dim);
    for j in 0..dim {
        cov[(j, j)] = s2;
        cov[(j + dim, j)] = -rate * s2;
        cov[(j, j + dim)] = -rate * s2;
        // the velocity spread: what ξ explains plus a little noise
        cov[(j + dim, j + dim)] = rate * rate * s2 * 1.01;
    }
    let gmm = Gmm::new(vec![1.0], vec![DVector::zeros(2 * dim)], vec![cov], name)?;
    Ok(ModelFile {
        format: FORMAT.into(),
        version: VERSION,
        kind: ModelKind::Dynamics,
        name: name.into(),
        state: dynamics_state(dim, unit, &format!("linear starter DS xi_dot = -{rate} xi")),
        attractor: Some(vec![0.0; dim]),
        lyapunov: None,
        warp: None,
        coupling: None,
        gmm: GmmData::from_gmm(&gmm),
        training: TrainingMetadata { stability_margin: Some(2.0 * rate), ..metadata(FitObjective::Mse) },
    })
}

/// `E[ξ_slave | ‖ξ_master‖] = slope · ‖ξ_master‖` (through the origin), Ψ spread `psi_scale`.
pub fn norm_coupling(
    name: &str,
    master_dim: usize,
    slope: &[f64],
    psi_scale: f64,
    slave_noise: f64,
    units: (&str, &str),
) -> Result<ModelFile> {
    let n = slope.len();
    let s2 = psi_scale * psi_scale;
    let mut cov = DMatrix::zeros(n + 1, n + 1);
    cov[(0, 0)] = s2;
    for r in 0..n {
        cov[(r + 1, 0)] = s2 * slope[r];
        cov[(0, r + 1)] = s2 * slope[r];
        for q in 0..n {
            cov[(r + 1, q + 1)] = s2 * slope[r] * slope[q] + if r == q { slave_noise * slave_noise } else { 0.0 };
        }
    }
    let gmm = Gmm::new(vec![1.0], vec![DVector::zeros(n + 1)], vec![cov], name)?;
    Ok(ModelFile {
        format: FORMAT.into(),
        version: VERSION,
        kind: ModelKind::Coupling,
        name: name.into(),
        state: StateDefinition {
            description: format!("starter coupling through the origin: slave = slope * |master|, slope {slope:?}"),
            input: StatePart { names: vec!["psi1".into()], unit: units.0.into() },
            output: StatePart { names: (1..=n).map(|i| format!("slave{i}")).collect(), unit: units.1.into() },
        },
        attractor: None,
        lyapunov: None,
        warp: None,
        coupling: Some(CouplingSpec { psi: CouplingFn::Norm, master_dim }),
        gmm: GmmData::from_gmm(&gmm),
        training: metadata(FitObjective::Em),
    })
}

/// Palm distance (m) from its goal at which the starter arm→hand coupling has the hand fully
/// open (the preshape); it closes linearly to the goal configuration at the goal. At 3–8 cm
/// the curling fingers reached the glass before the palm and hooked and dragged it.
pub const HAND_OPEN_DISTANCE: f64 = 0.012;

/// The five models of the CDS: `(file name, model)`.
pub fn starter_set() -> Result<Vec<(&'static str, ModelFile)>> {
    let open_direction: Vec<f64> =
        HAND_OPEN.iter().zip(HAND_GRASP).map(|(o, g)| (o - g) / HAND_OPEN_DISTANCE).collect();
    Ok(vec![
        ("gaze_ds.yaml", linear_dynamics("gaze_ds", 2, 6.0, 60.0, "px")?),
        ("arm_ds.yaml", linear_dynamics("arm_ds", 3, 2.0, 0.1, "m")?),
        // slow enough that the fingers wrap the glass (at rate 6 they flicked it away)
        ("hand_ds.yaml", linear_dynamics("hand_ds", 9, 1.5, 0.5, "rad")?),
        // the gaze does not pull the arm off its own path (no learned coupling yet)
        ("eye_arm_coupling.yaml", norm_coupling("eye_arm_coupling", 2, &[0.0; 3], 60.0, 0.05, ("px", "m"))?),
        // the hand stays open while the palm is far and closes as it arrives
        ("arm_hand_coupling.yaml", norm_coupling("arm_hand_coupling", 3, &open_direction, 0.1, 0.02, ("m", "rad"))?),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::model_file::LoadedModel;

    #[test]
    fn every_starter_model_loads_and_does_what_it_says() {
        for (file, model) in starter_set().unwrap() {
            let text = model.to_yaml().unwrap();
            let loaded = ModelFile::parse(&text, false).unwrap().to_model().unwrap_or_else(|e| panic!("{file}: {e}"));
            match loaded {
                LoadedModel::Dynamics(d) => {
                    let x: Vec<f64> = (0..d.dim()).map(|i| 0.01 * (i as f64 + 1.0)).collect();
                    let v = d.velocity(&x).unwrap();
                    let rate = -v[0] / x[0];
                    assert!(rate > 0.0 && (0..d.dim()).all(|i| (v[i] + rate * x[i]).abs() < 1e-9), "{file}: linear");
                }
                LoadedModel::Coupling(c) => {
                    assert!(c.relative_offset_at_origin() < 1e-9, "{file}: through the origin");
                }
                LoadedModel::Posture(_) => panic!("no posture starter"),
            }
        }
    }

    #[test]
    fn a_coupling_off_the_origin_is_refused_on_load() {
        let mut m = norm_coupling("off", 3, &[1.0; 9], 0.1, 0.02, ("m", "rad")).unwrap();
        for v in m.gmm.means[0].iter_mut().skip(1) {
            *v = 0.5;
        }
        let err = m.to_model().unwrap_err().to_string();
        assert!(err.contains("never reach its attractor"), "{err}");
    }
}
