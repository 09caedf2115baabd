//! Trajectory comparison measures used by the LASA benchmark and cross-validation.

/// Root mean squared point-to-point distance between two trajectories (point-major),
/// after resampling `b` to the length of `a` by linear interpolation in index.
pub fn rmse_resampled(a: &[f64], b: &[f64], dim: usize) -> f64 {
    let na = a.len() / dim;
    let nb = b.len() / dim;
    if na == 0 || nb == 0 {
        return f64::INFINITY;
    }
    let mut acc = 0.0;
    for i in 0..na {
        let s = if na > 1 { i as f64 * (nb - 1) as f64 / (na - 1) as f64 } else { 0.0 };
        let i0 = s.floor() as usize;
        let i1 = (i0 + 1).min(nb - 1);
        let w = s - i0 as f64;
        for j in 0..dim {
            let bj = (1.0 - w) * b[i0 * dim + j] + w * b[i1 * dim + j];
            acc += (a[i * dim + j] - bj).powi(2);
        }
    }
    (acc / na as f64).sqrt()
}

/// The RMS residual of the best non-increasing least-squares fit to `r` (pool adjacent
/// violators): how far, at least, any non-increasing sequence stays from `r` in the RMS.
pub fn non_increasing_residual_rms(r: &[f64]) -> f64 {
    if r.is_empty() {
        return 0.0;
    }
    // blocks of (sum, count) whose means do not increase
    let mut blocks: Vec<(f64, usize)> = Vec::with_capacity(r.len());
    for &v in r {
        blocks.push((v, 1));
        while blocks.len() > 1 {
            let (s1, c1) = blocks[blocks.len() - 1];
            let (s0, c0) = blocks[blocks.len() - 2];
            if s0 / c0 as f64 >= s1 / c1 as f64 {
                break;
            }
            blocks.pop();
            let last = blocks.len() - 1;
            blocks[last] = (s0 + s1, c0 + c1);
        }
    }
    let mut acc = 0.0;
    let mut i = 0;
    for (s, c) in blocks {
        let mean = s / c as f64;
        acc += r[i..i + c].iter().map(|v| (v - mean).powi(2)).sum::<f64>();
        i += c;
    }
    (acc / r.len() as f64).sqrt()
}

/// Dynamic time warping distance (sum of Euclidean point distances along the
/// optimal alignment, divided by the alignment length), O(na·nb) time, O(nb) memory.
pub fn dtw(a: &[f64], b: &[f64], dim: usize) -> f64 {
    let na = a.len() / dim;
    let nb = b.len() / dim;
    if na == 0 || nb == 0 {
        return f64::INFINITY;
    }
    let dist =
        |i: usize, j: usize| -> f64 { (0..dim).map(|k| (a[i * dim + k] - b[j * dim + k]).powi(2)).sum::<f64>().sqrt() };
    // (cost, path length) per cell.
    let mut prev = vec![(f64::INFINITY, 0usize); nb];
    let mut cur = vec![(f64::INFINITY, 0usize); nb];
    for i in 0..na {
        for j in 0..nb {
            let c = dist(i, j);
            let best = if i == 0 && j == 0 {
                (0.0, 0)
            } else {
                let mut m = (f64::INFINITY, 0);
                if i > 0 && prev[j].0 < m.0 {
                    m = prev[j];
                }
                if j > 0 && cur[j - 1].0 < m.0 {
                    m = cur[j - 1];
                }
                if i > 0 && j > 0 && prev[j - 1].0 < m.0 {
                    m = prev[j - 1];
                }
                m
            };
            cur[j] = (best.0 + c, best.1 + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    let (c, len) = prev[nb - 1];
    c / len as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_best_non_increasing_fit_leaves_the_rise_as_residual() {
        assert_eq!(non_increasing_residual_rms(&[5.0, 4.0, 4.0, 1.0]), 0.0, "already non-increasing");
        // 4 → 2 → 4 → 0: the best fit pools 2 and 4 at 3, residual 1 at two of four points
        let r = non_increasing_residual_rms(&[4.0, 2.0, 4.0, 0.0]);
        assert!((r - (2.0f64 / 4.0).sqrt()).abs() < 1e-12, "{r}");
        assert_eq!(non_increasing_residual_rms(&[]), 0.0);
    }

    #[test]
    fn rmse_is_zero_for_identical_paths_and_offset_for_shifted_ones() {
        let a: Vec<f64> = (0..20).flat_map(|i| [i as f64, 0.0]).collect();
        let b: Vec<f64> = (0..20).flat_map(|i| [i as f64, 1.0]).collect();
        assert!(rmse_resampled(&a, &a, 2) < 1e-12);
        assert!((rmse_resampled(&a, &b, 2) - 1.0).abs() < 1e-12);
        // Resampling: same line with 39 points.
        let c: Vec<f64> = (0..39).flat_map(|i| [i as f64 * 0.5, 0.0]).collect();
        assert!(rmse_resampled(&a, &c, 2) < 1e-12);
    }

    #[test]
    fn dtw_ignores_timing_but_not_shape() {
        let a: Vec<f64> = (0..20).map(|i| (i as f64 * 0.3).sin()).collect();
        // Same curve, each sample repeated: pure time warp.
        let b: Vec<f64> = a.iter().flat_map(|v| [*v, *v]).collect();
        assert!(dtw(&a, &b, 1) < 1e-12);
        // A perpendicular offset cannot be warped away.
        let p: Vec<f64> = (0..20).flat_map(|i| [i as f64, 0.0]).collect();
        let q: Vec<f64> = (0..20).flat_map(|i| [i as f64, 0.5]).collect();
        assert!((dtw(&p, &q, 2) - 0.5).abs() < 1e-12);
    }
}
