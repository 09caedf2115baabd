//! Demonstrated trajectories `{ξₜⁿ, ξ̇ₜⁿ}` (seed 002 §3.1) and their checks.

use nalgebra::{DMatrix, DVector};

use crate::ds::error::{CdsError, Result};

/// One demonstration: time stamps and states (point-major, `t.len() · dim`).
#[derive(Debug, Clone, PartialEq)]
pub struct Demo {
    pub t: Vec<f64>,
    pub x: Vec<f64>,
}

impl Demo {
    pub fn len(&self) -> usize {
        self.t.len()
    }
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    pub fn point(&self, i: usize, dim: usize) -> &[f64] {
        &self.x[i * dim..(i + 1) * dim]
    }
}

/// A validated set of demonstrations of equal state dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoSet {
    pub dim: usize,
    pub demos: Vec<Demo>,
    /// Where the demonstrations came from (file names), for error messages.
    pub source: String,
}

impl DemoSet {
    /// Validates: at least one demo, equal dimension, ≥ 3 points each, finite,
    /// strictly increasing time.
    pub fn new(dim: usize, demos: Vec<Demo>, source: impl Into<String>) -> Result<Self> {
        let source = source.into();
        if dim == 0 {
            return Err(CdsError::Dimension { what: format!("{source}: state dimension"), expected: 1, got: 0 });
        }
        if demos.is_empty() {
            return Err(CdsError::TooFewPoints { what: source, got: 0, needed: 1, reason: "no demonstrations".into() });
        }
        for (n, d) in demos.iter().enumerate() {
            if d.x.len() != d.t.len() * dim {
                return Err(CdsError::Dimension {
                    what: format!("{source}: demo {n} state values per point"),
                    expected: dim,
                    got: if d.t.is_empty() { 0 } else { d.x.len() / d.t.len() },
                });
            }
            if d.len() < 3 {
                return Err(CdsError::TooFewPoints {
                    what: format!("{source}: demo {n}"),
                    got: d.len(),
                    needed: 3,
                    reason: "velocities need neighbours".into(),
                });
            }
            if let Some(i) = d.x.iter().position(|v| !v.is_finite()) {
                return Err(CdsError::NonFinite {
                    what: source.clone(),
                    location: format!("demo {n}, point {}, coordinate {}", i / dim, i % dim),
                });
            }
            if let Some(i) = d.t.iter().position(|v| !v.is_finite()) {
                return Err(CdsError::NonFinite {
                    what: source.clone(),
                    location: format!("demo {n}, time of point {i}"),
                });
            }
            if let Some(i) = d.t.windows(2).position(|w| !(w[1] > w[0])) {
                return Err(CdsError::InvalidArgument {
                    name: format!("{source}: demo {n} time"),
                    reason: format!("not strictly increasing at point {}", i + 1),
                });
            }
        }
        Ok(Self { dim, demos, source })
    }

    pub fn n_points(&self) -> usize {
        self.demos.iter().map(|d| d.len()).sum()
    }

    /// Axis-aligned bounding box (min, max) of all states.
    pub fn bounding_box(&self) -> (DVector<f64>, DVector<f64>) {
        let mut lo = DVector::from_element(self.dim, f64::INFINITY);
        let mut hi = DVector::from_element(self.dim, f64::NEG_INFINITY);
        for d in &self.demos {
            for p in d.x.chunks(self.dim) {
                for j in 0..self.dim {
                    lo[j] = lo[j].min(p[j]);
                    hi[j] = hi[j].max(p[j]);
                }
            }
        }
        (lo, hi)
    }

    /// Mean end point, after checking that every demo ends within
    /// `rel_tol ·` (bounding-box diagonal) of it.
    pub fn common_attractor(&self, rel_tol: f64) -> Result<DVector<f64>> {
        let mut mean = DVector::zeros(self.dim);
        for d in &self.demos {
            mean += DVector::from_row_slice(d.point(d.len() - 1, self.dim));
        }
        mean /= self.demos.len() as f64;
        let (lo, hi) = self.bounding_box();
        let tolerance = rel_tol * (hi - lo).norm();
        for (n, d) in self.demos.iter().enumerate() {
            let distance = (DVector::from_row_slice(d.point(d.len() - 1, self.dim)) - &mean).norm();
            if distance > tolerance {
                return Err(CdsError::NoCommonAttractor { demo: n, distance, tolerance });
            }
        }
        Ok(mean)
    }

    /// Velocities by finite differences: central inside, forward at the start,
    /// zero at the last point (the demonstration ends at rest at the attractor).
    pub fn velocities(&self, demo: usize) -> Vec<f64> {
        let d = &self.demos[demo];
        let dim = self.dim;
        let n = d.len();
        let mut v = vec![0.0; n * dim];
        for i in 0..n - 1 {
            let (a, b) = if i == 0 { (0, 1) } else { (i - 1, i + 1) };
            let dt = d.t[b] - d.t[a];
            for j in 0..dim {
                v[i * dim + j] = (d.x[b * dim + j] - d.x[a * dim + j]) / dt;
            }
        }
        v
    }

    /// Training matrices (d×N) of states relative to `attractor` and their velocities,
    /// keeping every `stride`-th point of each demo (and always its last point).
    pub fn training_data(&self, attractor: &DVector<f64>, stride: usize) -> (DMatrix<f64>, DMatrix<f64>) {
        let stride = stride.max(1);
        let dim = self.dim;
        let mut xs = Vec::new();
        let mut vs = Vec::new();
        for (n, d) in self.demos.iter().enumerate() {
            let vel = self.velocities(n);
            let last = d.len() - 1;
            for i in (0..d.len()).filter(|i| i % stride == 0 || *i == last) {
                for j in 0..dim {
                    xs.push(d.x[i * dim + j] - attractor[j]);
                    vs.push(vel[i * dim + j]);
                }
            }
        }
        let n = xs.len() / dim;
        (DMatrix::from_column_slice(dim, n, &xs), DMatrix::from_column_slice(dim, n, &vs))
    }

    /// The subset of demos with the given indices (for cross-validation).
    pub fn subset(&self, idx: &[usize]) -> DemoSet {
        DemoSet {
            dim: self.dim,
            demos: idx.iter().map(|&i| self.demos[i].clone()).collect(),
            source: self.source.clone(),
        }
    }

    /// FNV-1a 64-bit hash of dimension, times and states (bit patterns), as hex.
    pub fn data_hash(&self) -> String {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |bytes: &[u8]| {
            for b in bytes {
                h ^= *b as u64;
                h = h.wrapping_mul(0x0000_0100_0000_01b3);
            }
        };
        eat(&(self.dim as u64).to_le_bytes());
        for d in &self.demos {
            eat(&(d.len() as u64).to_le_bytes());
            d.t.iter().chain(&d.x).for_each(|v| eat(&v.to_bits().to_le_bytes()));
        }
        format!("fnv1a64:{h:016x}")
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn line_demo(start: [f64; 2], n: usize) -> Demo {
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
        let x = (0..n)
            .flat_map(|i| {
                let s = 1.0 - i as f64 / (n - 1) as f64;
                [start[0] * s, start[1] * s]
            })
            .collect();
        Demo { t, x }
    }

    #[test]
    fn velocities_of_a_straight_line_are_constant_and_zero_at_the_end() {
        let set = DemoSet::new(2, vec![line_demo([1.0, 2.0], 11)], "t").unwrap();
        let v = set.velocities(0);
        for i in 0..10 {
            assert!((v[2 * i] + 1.0).abs() < 1e-9 && (v[2 * i + 1] + 2.0).abs() < 1e-9, "point {i}");
        }
        assert_eq!(&v[20..], &[0.0, 0.0]);
    }

    #[test]
    fn attractor_check_accepts_common_end_and_refuses_a_stray_demo() {
        let ok = DemoSet::new(2, vec![line_demo([1.0, 2.0], 11), line_demo([-1.0, 3.0], 11)], "t").unwrap();
        assert!(ok.common_attractor(0.05).unwrap().norm() < 1e-12);
        let mut stray = line_demo([1.0, 2.0], 11);
        stray.x[20] = 0.5;
        let bad = DemoSet::new(2, vec![line_demo([1.0, 2.0], 11), stray], "t").unwrap();
        assert!(matches!(bad.common_attractor(0.05), Err(CdsError::NoCommonAttractor { .. })));
    }

    #[test]
    fn bad_demos_are_refused() {
        let mut nan = line_demo([1.0, 2.0], 5);
        nan.x[3] = f64::NAN;
        assert!(matches!(DemoSet::new(2, vec![nan], "f.csv"), Err(CdsError::NonFinite { .. })));
        assert!(matches!(DemoSet::new(2, vec![line_demo([1.0, 2.0], 2)], "f.csv"), Err(CdsError::TooFewPoints { .. })));
        assert!(matches!(DemoSet::new(3, vec![line_demo([1.0, 2.0], 5)], "f.csv"), Err(CdsError::Dimension { .. })));
        let mut back = line_demo([1.0, 2.0], 5);
        back.t[3] = 0.0;
        assert!(DemoSet::new(2, vec![back], "f.csv").is_err());
    }

    #[test]
    fn hash_changes_with_data_and_subsampling_keeps_the_end() {
        let a = DemoSet::new(2, vec![line_demo([1.0, 2.0], 11)], "t").unwrap();
        let b = DemoSet::new(2, vec![line_demo([1.0, 2.1], 11)], "t").unwrap();
        assert_ne!(a.data_hash(), b.data_hash());
        let (x, _) = a.training_data(&DVector::zeros(2), 3);
        assert_eq!(x.ncols(), 5); // points 0, 3, 6, 9 and the last (10)
        assert!(x.column(4).norm() < 1e-12);
    }
}
