//! Grid search with k-fold cross-validation (seed 002 §4.1), folds formed over whole
//! demonstrations: SEDS over the number of components × the objective, EM couplings over
//! the number of components.

use crate::data::demonstration::trajectory::DemoSet;
use crate::data::model_file::{CvScore, FitObjective};
use crate::ds::coupling::CouplingFn;
use crate::ds::error::{CdsError, Result};
use crate::learn::evaluate::score_reproduction;
use crate::learn::gmm::em::{fit_em, EmConfig};
use crate::learn::seds::objective::Objective;
use crate::learn::train::{coupling_data, train_dynamics_at, DsTrainConfig};

/// Demo indices held out in each fold (round-robin). With fewer demos than
/// folds, every fold holds out one demo (leave-one-out).
pub fn folds(n_demos: usize, n_folds: usize) -> Vec<Vec<usize>> {
    let f = n_folds.min(n_demos).max(1);
    (0..f).map(|i| (0..n_demos).filter(|d| d % f == i).collect()).collect()
}

/// Mean held-out reproduction RMSE for every (K, objective, iteration budget) in the
/// grid (seed 002 §4.1: K and the SEDS settings, maximum iterations and criterion), sorted
/// ascending (best first); no budgets given: the base's. The budgets of one (K, objective)
/// are read off one optimisation per fold ([`train_dynamics_at`]). `progress` is called once
/// per (candidate, fold).
pub fn grid_search(
    demos: &DemoSet,
    ks: &[usize],
    objectives: &[Objective],
    max_iters: &[u64],
    n_folds: usize,
    base: &DsTrainConfig,
    mut progress: impl FnMut(),
) -> Result<Vec<CvScore>> {
    if demos.demos.len() < 2 {
        return Err(CdsError::TooFewPoints {
            what: demos.source.clone(),
            got: demos.demos.len(),
            needed: 2,
            reason: "cross-validation needs two demos".into(),
        });
    }
    let fs = folds(demos.demos.len(), n_folds);
    let mut scores = Vec::new();
    let budgets: Vec<u64> = if max_iters.is_empty() { vec![base.seds.max_iter] } else { max_iters.to_vec() };
    for &k in ks {
        for &objective in objectives {
            let mut cfg = base.clone();
            cfg.seds.k = k;
            cfg.seds.objective = objective;
            // the folds on every core: each fit is independent and deterministic; one
            // optimisation per fold serves every budget (they are nested)
            let fold_scores = |held: &Vec<usize>| -> Result<Vec<f64>> {
                let train_idx: Vec<usize> = (0..demos.demos.len()).filter(|i| !held.contains(i)).collect();
                let test = demos.subset(held);
                // a candidate that cannot be fitted on a fold (a covariance SEDS drives
                // singular) ranks last instead of ending the search
                let Ok(fits) = train_dynamics_at(&demos.subset(&train_idx), &cfg, &budgets) else {
                    return Ok(vec![f64::INFINITY; budgets.len()]);
                };
                fits.into_iter()
                    .map(|fit| match fit {
                        Ok(trained) => Ok(score_reproduction(&trained.model, &test, 10)?.rmse),
                        Err(_) => Ok(f64::INFINITY),
                    })
                    .collect()
            };
            let mut totals = vec![0.0; budgets.len()];
            for r in on_all_cores(&fs, &fold_scores) {
                for (total, score) in totals.iter_mut().zip(r?) {
                    *total += score;
                }
                for _ in &budgets {
                    progress();
                }
            }
            for (&max_iter, total) in budgets.iter().zip(totals) {
                let score = total / fs.len() as f64;
                scores.push(CvScore { k, objective: objective.into(), score, max_iter: Some(max_iter) });
            }
        }
    }
    scores.sort_by(|a, b| a.score.total_cmp(&b.score));
    if scores.first().is_none_or(|s| !s.score.is_finite()) {
        return Err(CdsError::Optimisation(format!("{}: no candidate of the grid could be fitted", demos.source)));
    }
    Ok(scores)
}

/// The data of one coupling fit: `[Ψ(master); slave]` pairs, one stride.
pub struct CouplingData<'a> {
    pub master: &'a DemoSet,
    pub slave: &'a DemoSet,
    pub psi: CouplingFn,
    pub stride: usize,
}

/// Negative mean held-out log-likelihood per point of an EM-fitted coupling for every K,
/// sorted ascending (best first). `em` gives everything but K. `progress` is called after
/// each fit.
pub fn coupling_grid_search(
    data: &CouplingData<'_>,
    ks: &[usize],
    n_folds: usize,
    em: &EmConfig,
    mut progress: impl FnMut(),
) -> Result<Vec<CvScore>> {
    let n = data.master.demos.len();
    let fs = folds(n, n_folds);
    if fs.len() < 2 {
        return Err(CdsError::TooFewPoints {
            what: data.master.source.clone(),
            got: n,
            needed: 2,
            reason: "cross-validation needs two demos".into(),
        });
    }
    let mut scores = Vec::new();
    for &k in ks {
        let mut total = 0.0;
        for held in &fs {
            let train_idx: Vec<usize> = (0..n).filter(|i| !held.contains(i)).collect();
            let pairs = |idx: &[usize]| {
                coupling_data(&data.master.subset(idx), &data.slave.subset(idx), &data.psi, data.stride)
            };
            let (train, test) = (pairs(&train_idx)?, pairs(held)?);
            let fit = fit_em(&train, &EmConfig { k, ..em.clone() })?;
            total += fit.gmm.log_likelihood(&test)? / test.ncols() as f64;
            progress();
        }
        scores.push(CvScore {
            k,
            objective: FitObjective::EmHeldoutNll,
            score: -total / fs.len() as f64,
            max_iter: None,
        });
    }
    scores.sort_by(|a, b| a.score.total_cmp(&b.score));
    Ok(scores)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folds_partition_the_demos() {
        let f = folds(7, 10);
        assert_eq!(f.len(), 7);
        let f = folds(25, 10);
        assert_eq!(f.len(), 10);
        let mut all: Vec<usize> = f.concat();
        all.sort();
        assert_eq!(all, (0..25).collect::<Vec<_>>());
    }
}

/// `f` of every item, in order, the items split over the machine's cores.
fn on_all_cores<T: Sync, R: Send>(items: &[T], f: &(dyn Fn(&T) -> R + Sync)) -> Vec<R> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get()).min(items.len()).max(1);
    let chunk = items.len().div_ceil(cores);
    std::thread::scope(|scope| {
        let handles: Vec<_> = items
            .chunks(chunk.max(1))
            .map(|part| scope.spawn(move || part.iter().map(f).collect::<Vec<R>>()))
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))).collect()
    })
}
