//! The diffeomorphism φ of [`crate::ds::diffeomorphism`] fitted so that the demonstrations,
//! mapped by it, no longer move away from the attractor, where SEDS (a mixture of linear
//! systems, each contracting towards the attractor) follows them closely (docs/seds_accuracy.md
//! §6).
//!
//! The matching is Perrin & Schlehuber-Caissier's (2016) greedy one, here from the
//! demonstrations to a spiral: source points `Xᵢ` (the mean demonstration relative to the
//! attractor, resampled in time), target points `Yᵢ = Xᵢ r₀(1 − sᵢ/S)/|Xᵢ|` (each point moved
//! along its own ray from the attractor to a distance that shrinks steadily with the source's
//! share `sᵢ/S` of its arc length, so the turning and the timing carry over). Each step takes
//! the point farthest from its target, `m = argmax |Yₘ − Xₘ|`, and adds the translation with
//! centre `Xₘ`, vector `v = β(Yₘ − Xₘ)` and the ρ (`ρ|v|` below a share of the
//! diffeomorphism's bound, the Gaussian not narrower than a share of the demos' reach) that
//! leaves the least `Σᵢ |Yᵢ − ψ(Xᵢ)|²` while `J_φ` keeps its stretch limit at the check
//! points; then `Xᵢ ← ψ(Xᵢ)`.

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::data::demonstration::trajectory::{Demo, DemoSet};
use crate::ds::diffeomorphism::{largest_strength, LocalTranslation, LocalTranslations};
use crate::ds::error::{CdsError, Result};

/// Settings of the matching.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WarpSettings {
    /// Most translations N.
    pub translations: usize,
    /// β: the share of the farthest point's gap one translation closes.
    pub step: f64,
    /// ρ|v| at most this share of [`largest_strength`] (below 1: `det J_ψ ≥ 1 −` this share).
    pub strength_share: f64,
    /// Each translation's Gaussian `exp(−ρ²r²)` at least this wide (1/ρ) as a share of the
    /// source's largest distance to the attractor: no crease between neighbouring demos.
    pub min_width: f64,
    /// The singular values of `J_φ` stay within `[1/max_stretch, max_stretch]` at the check
    /// points: φ neither squeezes a region so hard that `J_φ⁻¹ f` blows up there nor stretches
    /// it so far that the carried-back system crawls. A translation that would break this is
    /// tried with half its vector (up to [`HALVINGS`] times), then its point is left as it is.
    pub max_stretch: f64,
    /// Check points drawn (seeded) in the demonstrations' bounding box enlarged ×2, beside
    /// the source points.
    pub check_points: usize,
    /// Points of the resampled mean demonstration.
    pub points: usize,
    /// Stop when every point is within this share of the source's largest distance to the
    /// attractor of its target.
    pub tolerance: f64,
}

impl Default for WarpSettings {
    fn default() -> Self {
        Self {
            translations: 200,
            step: 0.5,
            strength_share: 0.5,
            min_width: 0.3,
            max_stretch: 50.0,
            check_points: 500,
            points: 100,
            tolerance: 1e-3,
        }
    }
}

/// Candidates of ρ per translation: `ρ_max · 2^(−i/2)`, i = 0 … this − 1.
const RHO_CANDIDATES: usize = 40;
/// A translation that breaks the stretch limit is retried with half its vector this often.
pub const HALVINGS: usize = 4;
/// Seed of the check points.
const CHECK_SEED: u64 = 23;

/// The translations moving each `source[i]` close to `target[i]` (both relative to the
/// attractor), keeping `J_φ` within the stretch limit at the source points and at `checks`.
pub fn fit_matching(
    source: &[DVector<f64>],
    target: &[DVector<f64>],
    checks: &[DVector<f64>],
    settings: &WarpSettings,
) -> Result<LocalTranslations> {
    let dim = source.first().map_or(0, |p| p.len());
    if source.len() != target.len()
        || source.is_empty()
        || source.iter().chain(target).chain(checks).any(|p| p.len() != dim)
    {
        return Err(CdsError::Dimension {
            what: "warp matching: target points".into(),
            expected: source.len(),
            got: target.len(),
        });
    }
    let valid = settings.step > 0.0
        && settings.step <= 1.0
        && settings.strength_share > 0.0
        && settings.strength_share < 1.0
        && settings.min_width > 0.0
        && settings.max_stretch > 1.0;
    if !valid {
        return Err(CdsError::InvalidArgument {
            name: "warp settings".into(),
            reason: format!(
                "step {} must be in (0, 1], strength share {} in (0, 1), min width {} > 0, max stretch {} > 1",
                settings.step, settings.strength_share, settings.min_width, settings.max_stretch
            ),
        });
    }
    let scale = source.iter().map(|p| p.norm()).fold(0.0, f64::max);
    // the points followed through the map so far, the source's first, and `J_φ` at each
    let n = source.len();
    let mut at: Vec<DVector<f64>> = source.iter().chain(checks).cloned().collect();
    let mut jacobians = vec![DMatrix::identity(dim, dim); at.len()];
    // `J_ψ J_φ` at every followed point, or None once one leaves the stretch limit
    let stretched = |t: &LocalTranslation, at: &[DVector<f64>], jacobians: &[DMatrix<f64>]| {
        at.iter()
            .zip(jacobians)
            .map(|(p, j)| {
                let next = t.jacobian(p.as_slice()) * j;
                let sv = next.singular_values();
                (sv.max() <= settings.max_stretch && sv.min() >= 1.0 / settings.max_stretch).then_some(next)
            })
            .collect::<Option<Vec<_>>>()
    };
    let mut terms = Vec::new();
    // points whose translation could not keep the limit are left where they are
    let mut blocked = vec![false; n];
    'terms: while terms.len() < settings.translations {
        let (m, gap) = at[..n]
            .iter()
            .zip(target)
            .map(|(a, b)| (b - a).norm())
            .enumerate()
            .filter(|(i, _)| !blocked[*i])
            .fold((0, 0.0), |best, (i, g)| if g > best.1 { (i, g) } else { best });
        if !(gap > settings.tolerance * scale) {
            break;
        }
        let mut vector = (&target[m] - &at[m]) * settings.step;
        for _ in 0..=HALVINGS {
            let rho_max =
                (settings.strength_share * largest_strength() / vector.norm()).min(1.0 / (settings.min_width * scale));
            let mut candidates: Vec<(f64, LocalTranslation)> = (0..RHO_CANDIDATES)
                .map(|i| {
                    let t = LocalTranslation {
                        center: at[m].clone(),
                        vector: vector.clone(),
                        rho: rho_max * 2f64.powf(-(i as f64) / 2.0),
                    };
                    (matching_error(&t, &at[..n], target), t)
                })
                .collect();
            candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((t, next)) =
                candidates.into_iter().find_map(|(_, t)| stretched(&t, &at, &jacobians).map(|next| (t, next)))
            {
                jacobians = next;
                for p in at.iter_mut() {
                    t.apply_in_place(p.as_mut_slice());
                }
                terms.push(t);
                continue 'terms;
            }
            vector *= 0.5;
        }
        blocked[m] = true;
    }
    LocalTranslations::new(dim, terms, "warp matching")
}

/// `Σᵢ |Yᵢ − ψ(Xᵢ)|²`.
fn matching_error(t: &LocalTranslation, x: &[DVector<f64>], target: &[DVector<f64>]) -> f64 {
    x.iter()
        .zip(target)
        .map(|(a, b)| {
            let mut p = a.as_slice().to_vec();
            t.apply_in_place(&mut p);
            p.iter().zip(b.iter()).map(|(u, w)| (u - w).powi(2)).sum::<f64>()
        })
        .sum()
}

/// Seeded points uniform in the demonstrations' bounding box enlarged ×2, relative to
/// `attractor`.
fn check_points(demos: &DemoSet, attractor: &DVector<f64>, n: usize) -> Vec<DVector<f64>> {
    let (lo, hi) = demos.bounding_box();
    let mut rng = ChaCha8Rng::seed_from_u64(CHECK_SEED);
    (0..n)
        .map(|_| {
            DVector::from_iterator(
                demos.dim,
                (0..demos.dim).map(|j| {
                    let (c, h) = (0.5 * (lo[j] + hi[j]), hi[j] - lo[j]);
                    let v = if h > 0.0 { rng.random_range(c - h..c + h) } else { c };
                    v - attractor[j]
                }),
            )
        })
        .collect()
}

/// φ straightening the mean of `demos` (each resampled to `settings.points` at equal shares
/// of its duration) about `attractor`.
pub fn fit_straightening(
    demos: &DemoSet,
    attractor: &DVector<f64>,
    settings: &WarpSettings,
) -> Result<LocalTranslations> {
    let d = demos.dim;
    let n = settings.points.max(2);
    let mut mean = vec![DVector::<f64>::zeros(d); n];
    for demo in &demos.demos {
        let (t0, t1) = (demo.t[0], demo.t[demo.len() - 1]);
        for (i, m) in mean.iter_mut().enumerate() {
            let t = t0 + (t1 - t0) * i as f64 / (n - 1) as f64;
            let j = demo.t.partition_point(|&s| s <= t).clamp(1, demo.len() - 1);
            let w = ((t - demo.t[j - 1]) / (demo.t[j] - demo.t[j - 1])).clamp(0.0, 1.0);
            for c in 0..d {
                let a = demo.x[(j - 1) * d + c];
                let b = demo.x[j * d + c];
                m[c] += (a + w * (b - a) - attractor[c]) / demos.demos.len() as f64;
            }
        }
    }
    // the mean ends at the attractor's own point
    if let Some(last) = mean.last_mut() {
        last.fill(0.0);
    }
    let mut arc = vec![0.0; n];
    for i in 1..n {
        arc[i] = arc[i - 1] + (&mean[i] - &mean[i - 1]).norm();
    }
    let total = arc[n - 1];
    if !(total > 0.0) {
        return Err(CdsError::InvalidArgument {
            name: format!("{}: warp", demos.source),
            reason: "the mean demonstration does not move".into(),
        });
    }
    // the spiral: each point along its ray from the attractor to the distance r₀(1 − s/S)
    let r0 = mean[0].norm();
    let target: Vec<DVector<f64>> = mean
        .iter()
        .zip(&arc)
        .map(|(p, s)| if p.norm() > 0.0 { p * (r0 * (1.0 - s / total) / p.norm()) } else { p.clone() })
        .collect();
    fit_matching(&mean, &target, &check_points(demos, attractor, settings.check_points), settings)
}

/// The demonstrations mapped by φ about `attractor`: `ξ* + φ(ξ − ξ*)` at every point (their
/// finite-difference velocities are then those of the mapped paths).
pub fn warp_demos(demos: &DemoSet, attractor: &DVector<f64>, phi: &LocalTranslations) -> Result<DemoSet> {
    let d = demos.dim;
    let mapped = demos
        .demos
        .iter()
        .map(|demo| Demo {
            t: demo.t.clone(),
            x: demo
                .x
                .chunks(d)
                .flat_map(|p| {
                    let y: Vec<f64> = p.iter().zip(attractor.iter()).map(|(a, b)| a - b).collect();
                    (phi.apply(&y) + attractor).iter().copied().collect::<Vec<_>>()
                })
                .collect(),
        })
        .collect();
    DemoSet::new(d, mapped, format!("{} (warped)", demos.source))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Demonstrations that leave the attractor at (1, 0) before they turn ~190° to it:
    /// distance `(1 − s)(0.4 + 2s)` (0.4 → 0.72 → 0), five a little apart.
    fn excursions() -> DemoSet {
        let demos = (0..5)
            .map(|n| {
                let scale = 1.0 + 0.03 * n as f64;
                let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
                let x = t
                    .iter()
                    .flat_map(|&time| {
                        let s = time / 1.99;
                        let (r, a) = (scale * (1.0 - s) * (0.4 + 2.0 * s), 1.05 * std::f64::consts::PI * s);
                        [1.0 + r * a.cos(), r * a.sin()]
                    })
                    .collect();
                Demo { t, x }
            })
            .collect();
        DemoSet::new(2, demos, "excursions").unwrap()
    }

    /// The largest rise of a demo's distance to the attractor above its least distance so far.
    fn worst_rise(set: &DemoSet, attractor: &DVector<f64>) -> f64 {
        set.demos
            .iter()
            .map(|dm| {
                let mut least = f64::INFINITY;
                dm.x.chunks(2)
                    .map(|p| {
                        let r = (DVector::from_column_slice(p) - attractor).norm();
                        least = least.min(r);
                        r - least
                    })
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_straightened_demonstrations_no_longer_move_away_from_the_attractor() {
        let demos = excursions();
        let attractor = DVector::from_column_slice(&[1.0, 0.0]);
        let phi = fit_straightening(&demos, &attractor, &WarpSettings::default()).unwrap();
        let warped = warp_demos(&demos, &attractor, &phi).unwrap();
        let (before, after) = (worst_rise(&demos, &attractor), worst_rise(&warped, &attractor));
        assert!(
            before > 0.3 && after < 0.1 * before,
            "rise {before:.3} → {after:.3}, {} translations",
            phi.terms().len()
        );
        // the attractor stays where it was
        let end = warped.demos[0].point(warped.demos[0].len() - 1, 2);
        assert!((end[0] - 1.0).abs() < 1e-12 && end[1].abs() < 1e-12);
    }

    #[test]
    fn the_map_keeps_its_stretch_limit_at_the_check_points() {
        let demos = excursions();
        let attractor = DVector::from_column_slice(&[1.0, 0.0]);
        let settings = WarpSettings { max_stretch: 3.0, ..Default::default() };
        let phi = fit_straightening(&demos, &attractor, &settings).unwrap();
        let loose =
            fit_straightening(&demos, &attractor, &WarpSettings { max_stretch: 1e6, ..Default::default() }).unwrap();
        let worst = |phi: &LocalTranslations| {
            check_points(&demos, &attractor, settings.check_points)
                .iter()
                .map(|p| {
                    let sv = phi.jacobian(p.as_slice()).singular_values();
                    sv.max().max(1.0 / sv.min())
                })
                .fold(0.0, f64::max)
        };
        assert!(worst(&phi) <= 3.0 + 1e-9, "{}", worst(&phi));
        assert!(worst(&loose) > 3.0, "the limit binds on these demos: {}", worst(&loose));
    }
}
