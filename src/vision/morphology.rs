//! Binary opening and closing of a log-polar class mask (seed 002 §3.4: "we apply binary
//! morphological operations to remove outliers").
//!
//! Masks are row-major `rows × cols` bytes holding 0 or 1, rows = angle (cyclic: row 0
//! neighbours row `rows − 1`), cols = log radius (not cyclic). The structuring element is
//! the `(2k+1) × (2k+1)` square, applied separably (a square is the product of a row and a
//! column segment). Beyond the radius ends, erosion sees 1 and dilation sees 0 (the
//! border does not erode, as in OpenCV's default). Opening (erode, dilate) removes specks
//! smaller than the square; closing (dilate, erode) fills holes such as specular
//! highlights.

use serde::{Deserialize, Serialize};

/// Radii of the square structuring elements; 0 skips the operation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MorphologyConfig {
    pub open_radius: usize,
    pub close_radius: usize,
}

impl Default for MorphologyConfig {
    fn default() -> Self {
        Self { open_radius: 1, close_radius: 1 }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Op {
    Erode,
    Dilate,
}

impl Op {
    #[inline(always)]
    fn apply(self, a: u8, b: u8) -> u8 {
        match self {
            Op::Erode => a & b,
            Op::Dilate => a | b,
        }
    }
}

/// Scratch buffers for in-place open/close of one mask size.
#[derive(Debug, Clone)]
pub struct Morphology {
    rows: usize,
    cols: usize,
    tmp: Vec<u8>,
}

impl Morphology {
    pub fn new(rows: usize, cols: usize) -> Self {
        Self { rows, cols, tmp: vec![0; rows * cols] }
    }

    /// Opening then closing of `mask` in place.
    pub fn open_close(&mut self, mask: &mut [u8], config: MorphologyConfig) {
        self.open(mask, config.open_radius);
        self.close(mask, config.close_radius);
    }

    /// Erosion then dilation by the `(2k+1)²` square.
    pub fn open(&mut self, mask: &mut [u8], k: usize) {
        if k > 0 {
            self.filter(mask, k, Op::Erode);
            self.filter(mask, k, Op::Dilate);
        }
    }

    /// Dilation then erosion by the `(2k+1)²` square.
    pub fn close(&mut self, mask: &mut [u8], k: usize) {
        if k > 0 {
            self.filter(mask, k, Op::Dilate);
            self.filter(mask, k, Op::Erode);
        }
    }

    /// Square min/max filter in place: along each row into `tmp`, then across rows back.
    fn filter(&mut self, mask: &mut [u8], k: usize, op: Op) {
        let (rows, cols) = (self.rows, self.cols);
        assert_eq!(mask.len(), rows * cols, "mask size");
        // Beyond the radius ends erosion sees 1 and dilation 0: both leave the value as it
        // is, so the border terms are simply skipped.
        // along the radius (columns), not cyclic: whole-slice operations (vectorised)
        for (src, dst) in mask.chunks_exact(cols).zip(self.tmp.chunks_exact_mut(cols)) {
            dst.copy_from_slice(src);
            for o in 1..=k.min(cols - 1) {
                // dst[j] op= src[j - o] for j ≥ o, and dst[j] op= src[j + o] for j + o < cols
                for (d, &a) in dst[o..].iter_mut().zip(&src[..cols - o]) {
                    *d = op.apply(*d, a);
                }
                for (d, &a) in dst[..cols - o].iter_mut().zip(&src[o..]) {
                    *d = op.apply(*d, a);
                }
            }
        }
        // across the angle (rows), cyclic
        let k = k.min(rows / 2);
        for i in 0..rows {
            let dst = &mut mask[i * cols..(i + 1) * cols];
            dst.copy_from_slice(&self.tmp[i * cols..(i + 1) * cols]);
            for o in 1..=k {
                let up = &self.tmp[((i + rows - o) % rows) * cols..][..cols];
                let down = &self.tmp[((i + o) % rows) * cols..][..cols];
                for ((d, &a), &b) in dst.iter_mut().zip(up).zip(down) {
                    *d = op.apply(*d, op.apply(a, b));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(rows: usize, cols: usize, set: &[(usize, usize)]) -> Vec<u8> {
        let mut m = vec![0u8; rows * cols];
        for &(i, j) in set {
            m[i * cols + j] = 1;
        }
        m
    }

    #[test]
    fn opening_removes_a_speck_and_keeps_a_block() {
        let (rows, cols) = (10, 12);
        let mut set = vec![(1, 1)];
        for i in 4..8 {
            for j in 5..9 {
                set.push((i, j));
            }
        }
        let mut m = grid(rows, cols, &set);
        let mut morph = Morphology::new(rows, cols);
        morph.open(&mut m, 1);
        assert_eq!(m[cols + 1], 0, "speck removed");
        assert_eq!(m.iter().map(|&v| v as usize).sum::<usize>(), 16, "4x4 block kept");
    }

    #[test]
    fn closing_fills_a_hole_and_wraps_in_angle() {
        let (rows, cols) = (8, 10);
        // a 3-row band across rows 7, 0, 1 (wrapping) with a hole at (0, 4)
        let mut set = vec![];
        for i in [7, 0, 1] {
            for j in 2..7 {
                if !(i == 0 && j == 4) {
                    set.push((i, j));
                }
            }
        }
        let mut m = grid(rows, cols, &set);
        let mut morph = Morphology::new(rows, cols);
        morph.close(&mut m, 1);
        assert_eq!(m[4], 1, "hole filled");
        // opening keeps the wrapped band intact (it is 3 rows thick across the wrap)
        morph.open(&mut m, 1);
        assert_eq!(m.iter().map(|&v| v as usize).sum::<usize>(), 15);
    }

    #[test]
    fn border_does_not_erode() {
        let (rows, cols) = (6, 5);
        let mut m = vec![1u8; rows * cols];
        Morphology::new(rows, cols).open(&mut m, 1);
        assert!(m.iter().all(|&v| v == 1));
    }
}
