//! Seeded k-means++ initialisation (Arthur & Vassilvitskii 2007) with a few Lloyd steps.

use nalgebra::{DMatrix, DVector};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Returns `k` centres and the index of the nearest centre for every column of `data`.
pub fn kmeans_pp(
    data: &DMatrix<f64>,
    k: usize,
    lloyd_steps: usize,
    rng: &mut ChaCha8Rng,
) -> (Vec<DVector<f64>>, Vec<usize>) {
    let n = data.ncols();
    let mut centres: Vec<DVector<f64>> = Vec::with_capacity(k);
    centres.push(data.column(rng.random_range(0..n)).into_owned());
    let mut d2: Vec<f64> = (0..n).map(|i| (data.column(i) - &centres[0]).norm_squared()).collect();
    while centres.len() < k {
        let total: f64 = d2.iter().sum();
        let idx = if total > 0.0 {
            let mut r = rng.random::<f64>() * total;
            let mut chosen = n - 1;
            for (i, w) in d2.iter().enumerate() {
                if r < *w {
                    chosen = i;
                    break;
                }
                r -= w;
            }
            chosen
        } else {
            rng.random_range(0..n)
        };
        let c = data.column(idx).into_owned();
        for (i, v) in d2.iter_mut().enumerate() {
            *v = v.min((data.column(i) - &c).norm_squared());
        }
        centres.push(c);
    }
    let mut labels = vec![0usize; n];
    for step in 0..=lloyd_steps {
        for (i, label) in labels.iter_mut().enumerate() {
            let col = data.column(i);
            let mut best = (f64::INFINITY, 0);
            for (c, centre) in centres.iter().enumerate() {
                let dist = (col - centre).norm_squared();
                if dist < best.0 {
                    best = (dist, c);
                }
            }
            *label = best.1;
        }
        if step == lloyd_steps {
            break;
        }
        let mut sums = vec![DVector::zeros(data.nrows()); k];
        let mut counts = vec![0usize; k];
        for (i, &l) in labels.iter().enumerate() {
            sums[l] += data.column(i);
            counts[l] += 1;
        }
        for c in 0..k {
            if counts[c] > 0 {
                centres[c] = &sums[c] / counts[c] as f64;
            }
        }
    }
    (centres, labels)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn separates_two_well_separated_clusters() {
        let mut cols = Vec::new();
        for i in 0..20 {
            let e = (i as f64) * 0.01;
            cols.extend_from_slice(&[e, -e]);
            cols.extend_from_slice(&[10.0 + e, 10.0 - e]);
        }
        let data = DMatrix::from_column_slice(2, 40, &cols);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let (centres, labels) = kmeans_pp(&data, 2, 5, &mut rng);
        assert!(labels.iter().step_by(2).all(|&l| l == labels[0]));
        assert!(labels.iter().skip(1).step_by(2).all(|&l| l != labels[0]));
        let gap = (&centres[0] - &centres[1]).norm();
        assert!(gap > 13.0, "centres too close: {gap}");
    }
}
