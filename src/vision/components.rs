//! Connected components of a log-polar class mask and the biggest blob (seed 002 §3.4:
//! "we group segmented regions in blobs. The centroid of the biggest blob in each image is
//! back-projected from the log-polar domain to the original image coordinates").
//!
//! 8-connectivity on the log-polar grid with the angle cyclic (row 0 touches row
//! `rows − 1`). Labelling works on runs (maximal horizontal stretches of set pixels):
//! runs of consecutive rows are joined by union–find when they overlap or touch
//! diagonally. Per blob the area and centroid are Cartesian,
//! `area = Σ A_k`, `centroid = Σ A_k (x_k, y_k) / area`, with the sector areas `A_k` and
//! exact back-projections `(x_k, y_k)` of [`super::log_polar::LogPolarMap`]; since those
//! weights are fixed, their prefix sums per row are precomputed ([`BlobWeights`]) and a
//! run's moments cost three subtractions. "Biggest" = largest Cartesian area.

use nalgebra::Point2;

/// The biggest blob of one mask.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blob {
    /// Back-projected centroid, Cartesian px (pixel centres at integers, y down).
    pub centroid: Point2<f64>,
    /// Cartesian area, px².
    pub area_px2: f64,
    /// Number of log-polar pixels in the blob.
    pub log_polar_pixels: u32,
}

/// Per-row prefix sums of `A`, `A·x`, `A·y` over a `rows × cols` grid.
#[derive(Debug, Clone)]
pub struct BlobWeights {
    rows: usize,
    cols: usize,
    area: Vec<f64>,
    ax: Vec<f64>,
    ay: Vec<f64>,
}

impl BlobWeights {
    /// From per-pixel back-projections and areas (row-major).
    pub fn from_per_pixel(rows: usize, cols: usize, back_x: &[f32], back_y: &[f32], area: &[f32]) -> Self {
        let n = rows * cols;
        assert!(back_x.len() == n && back_y.len() == n && area.len() == n, "weight sizes");
        let len = rows * (cols + 1);
        let mut w = Self {
            rows,
            cols,
            area: Vec::with_capacity(len),
            ax: Vec::with_capacity(len),
            ay: Vec::with_capacity(len),
        };
        for i in 0..rows {
            let (mut a, mut sx, mut sy) = (0.0, 0.0, 0.0);
            w.area.push(0.0);
            w.ax.push(0.0);
            w.ay.push(0.0);
            for k in i * cols..(i + 1) * cols {
                a += area[k] as f64;
                sx += area[k] as f64 * back_x[k] as f64;
                sy += area[k] as f64 * back_y[k] as f64;
                w.area.push(a);
                w.ax.push(sx);
                w.ay.push(sy);
            }
        }
        w
    }

    /// `(Σ A, Σ A x, Σ A y)` over columns `start..end` of `row`.
    #[inline]
    fn run(&self, row: usize, start: usize, end: usize) -> (f64, f64, f64) {
        let base = row * (self.cols + 1);
        let (a, b) = (base + start, base + end);
        (self.area[b] - self.area[a], self.ax[b] - self.ax[a], self.ay[b] - self.ay[a])
    }
}

#[derive(Debug, Clone, Copy)]
struct Run {
    row: u32,
    start: u32,
    /// exclusive
    end: u32,
}

#[derive(Debug, Clone, Copy, Default)]
struct Moments {
    area: f64,
    sx: f64,
    sy: f64,
    count: u32,
}

/// Reusable labelling buffers for one mask size.
#[derive(Debug, Clone)]
pub struct Components {
    rows: usize,
    cols: usize,
    runs: Vec<Run>,
    /// First run of each row; `row_start[rows]` = number of runs.
    row_start: Vec<usize>,
    parent: Vec<u32>,
    moments: Vec<Moments>,
}

impl Components {
    pub fn new(rows: usize, cols: usize) -> Self {
        // at most ⌈cols/2⌉ runs per row
        let max_runs = rows * cols.div_ceil(2);
        Self {
            rows,
            cols,
            runs: Vec::with_capacity(max_runs),
            row_start: Vec::with_capacity(rows + 1),
            parent: Vec::with_capacity(max_runs),
            moments: Vec::with_capacity(max_runs),
        }
    }

    #[inline]
    fn find(parent: &mut [u32], mut a: u32) -> u32 {
        while parent[a as usize] != a {
            let p = parent[a as usize];
            parent[a as usize] = parent[p as usize]; // path halving
            a = p;
        }
        a
    }

    #[inline]
    fn union(parent: &mut [u32], a: u32, b: u32) {
        let (ra, rb) = (Self::find(parent, a), Self::find(parent, b));
        if ra != rb {
            let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
            parent[hi as usize] = lo;
        }
    }

    /// Joins the runs `a` (one row) with the runs `b` (the adjacent row) that touch them
    /// with 8-connectivity: `[s1, e1)` and `[s2, e2)` touch iff `s1 ≤ e2 ∧ s2 ≤ e1`.
    fn join_rows(runs: &[Run], parent: &mut [u32], a: std::ops::Range<usize>, b: std::ops::Range<usize>) {
        let mut j = b.start;
        for i in a {
            let r = runs[i];
            while j < b.end && runs[j].end < r.start {
                j += 1;
            }
            let mut k = j;
            while k < b.end && runs[k].start <= r.end {
                Self::union(parent, i as u32, k as u32);
                k += 1;
            }
        }
    }

    /// Labels `mask` (0/1, `rows × cols`) and returns the biggest blob of Cartesian area
    /// ≥ `min_area_px2`.
    pub fn biggest_blob(&mut self, mask: &[u8], weights: &BlobWeights, min_area_px2: f64) -> Option<Blob> {
        let (rows, cols) = (self.rows, self.cols);
        assert!(mask.len() == rows * cols && weights.rows == rows && weights.cols == cols, "mask/weights size");
        self.runs.clear();
        self.row_start.clear();
        self.parent.clear();
        for (i, row) in mask.chunks_exact(cols).enumerate() {
            self.row_start.push(self.runs.len());
            let mut j = 0;
            while j < cols {
                match row[j..].iter().position(|&v| v != 0) {
                    None => break,
                    Some(o) => j += o,
                }
                let start = j;
                j += row[j..].iter().position(|&v| v == 0).unwrap_or(cols - j);
                self.parent.push(self.runs.len() as u32);
                self.runs.push(Run { row: i as u32, start: start as u32, end: j as u32 });
            }
            if i > 0 {
                let (prev, cur) = (self.row_start[i - 1]..self.row_start[i], self.row_start[i]..self.runs.len());
                Self::join_rows(&self.runs, &mut self.parent, cur, prev);
            }
        }
        self.row_start.push(self.runs.len());
        if rows > 2 {
            // the angle wraps: row 0 touches row rows − 1
            let (first, last) = (self.row_start[0]..self.row_start[1], self.row_start[rows - 1]..self.row_start[rows]);
            Self::join_rows(&self.runs, &mut self.parent, first, last);
        }
        self.moments.clear();
        self.moments.resize(self.runs.len(), Moments::default());
        for (i, run) in self.runs.iter().enumerate() {
            let root = Self::find(&mut self.parent, i as u32) as usize;
            let (a, sx, sy) = weights.run(run.row as usize, run.start as usize, run.end as usize);
            let m = &mut self.moments[root];
            m.area += a;
            m.sx += sx;
            m.sy += sy;
            m.count += run.end - run.start;
        }
        let best = self
            .moments
            .iter()
            .filter(|m| m.count > 0 && m.area >= min_area_px2 && m.area > 0.0)
            .max_by(|a, b| a.area.total_cmp(&b.area))?;
        Some(Blob {
            centroid: Point2::new(best.sx / best.area, best.sy / best.area),
            area_px2: best.area,
            log_polar_pixels: best.count,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flat "map": every pixel weighs 1 and back-projects to (col, row).
    fn flat(rows: usize, cols: usize) -> BlobWeights {
        let mut bx = vec![];
        let mut by = vec![];
        for i in 0..rows {
            for j in 0..cols {
                bx.push(j as f32);
                by.push(i as f32);
            }
        }
        BlobWeights::from_per_pixel(rows, cols, &bx, &by, &vec![1.0; rows * cols])
    }

    #[test]
    fn picks_the_biggest_blob_with_its_centroid() {
        let (rows, cols) = (10, 10);
        let mut m = vec![0u8; rows * cols];
        for (i, j) in [(1, 1), (1, 2), (2, 1)] {
            m[i * cols + j] = 1;
        }
        // a U shape (joins only through the bottom): labels merge late
        for i in 5..9 {
            m[i * cols + 5] = 1;
            m[i * cols + 8] = 1;
        }
        for j in 5..9 {
            m[8 * cols + j] = 1;
        }
        let b = Components::new(rows, cols).biggest_blob(&m, &flat(rows, cols), 0.0).expect("blob");
        assert_eq!(b.log_polar_pixels, 10);
        assert!((b.centroid.x - 6.5).abs() < 1e-12);
        // rows 5..8 twice (52) + row 8 twice more (16) = 68/10
        assert!((b.centroid.y - 6.8).abs() < 1e-12, "{}", b.centroid.y);
    }

    #[test]
    fn diagonal_touch_joins_and_a_gap_separates() {
        let (rows, cols) = (4, 8);
        let mut m = vec![0u8; rows * cols];
        m[1] = 1; // (0,1)
        m[cols + 2] = 1; // (1,2): diagonal to (0,1)
        m[3 * cols + 5] = 1; // far away
        let mut c = Components::new(rows, cols);
        let b = c.biggest_blob(&m, &flat(rows, cols), 0.0).expect("blob");
        assert_eq!(b.log_polar_pixels, 2);
        m[cols + 2] = 0;
        m[cols + 3] = 1; // (1,3): two columns from (0,1): separate
        let b = c.biggest_blob(&m, &flat(rows, cols), 0.0).expect("blob");
        assert_eq!(b.log_polar_pixels, 1);
    }

    #[test]
    fn joins_across_the_angle_wrap_and_respects_min_area() {
        let (rows, cols) = (8, 6);
        let mut m = vec![0u8; rows * cols];
        m[2] = 1; // row 0
        m[7 * cols + 3] = 1; // row 7, diagonal neighbour across the wrap
        m[4 * cols] = 1; // a single pixel elsewhere
        let w = flat(rows, cols);
        let mut c = Components::new(rows, cols);
        let b = c.biggest_blob(&m, &w, 0.0).expect("blob");
        assert_eq!(b.log_polar_pixels, 2);
        assert!(c.biggest_blob(&m, &w, 3.0).is_none());
        assert!(c.biggest_blob(&vec![0; rows * cols], &w, 0.0).is_none());
    }

    #[test]
    fn a_full_mask_and_a_checkerboard() {
        let (rows, cols) = (150, 150);
        let w = flat(rows, cols);
        let mut c = Components::new(rows, cols);
        let b = c.biggest_blob(&vec![1u8; rows * cols], &w, 0.0).expect("blob");
        assert_eq!(b.log_polar_pixels as usize, rows * cols);
        // a checkerboard is one blob with 8-connectivity
        let cb: Vec<u8> = (0..rows * cols).map(|k| ((k / cols + k % cols) % 2) as u8).collect();
        let b = c.biggest_blob(&cb, &w, 0.0).expect("blob");
        assert_eq!(b.log_polar_pixels as usize, rows * cols / 2);
    }
}
