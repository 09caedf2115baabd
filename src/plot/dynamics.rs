//! PNG plots: streamlines with demonstrations (like Fig. 8 of seed 002) and
//! regression plots with GMM envelopes (like Fig. 10). Text is drawn with
//! DejaVu Sans when it is installed; without it the plots carry no text.

use std::path::Path;

use nalgebra::{DMatrix, DVector};
use plotters::prelude::*;

use crate::data::demonstration::trajectory::DemoSet;
use crate::ds::coupling::Coupling;
use crate::ds::dynamics::DynamicsModel;
use crate::ds::error::{CdsError, Result};
use crate::ds::gmm::Gmm;

use super::font_available;

fn plot_err(path: &Path, e: impl std::fmt::Display) -> CdsError {
    CdsError::Parse { path: path.into(), message: format!("plotting failed: {e}") }
}

/// Range of one coordinate with a relative margin.
fn padded(lo: f64, hi: f64, factor: f64) -> (f64, f64) {
    let c = 0.5 * (lo + hi);
    let h = 0.5 * (hi - lo).max(1e-9) * factor;
    (c - h, c + h)
}

/// Streamlines of a 2-D model over the demonstrations' bounding box ×1.5 (or the
/// GMM's ±3σ box without demonstrations), demos in red, attractor as a black cross.
pub fn plot_streamlines(model: &DynamicsModel, demos: Option<&DemoSet>, out: &Path) -> Result<()> {
    if model.dim() != 2 {
        return Err(CdsError::Dimension { what: "streamline plot state".into(), expected: 2, got: model.dim() });
    }
    if let Some(d) = demos.filter(|d| d.dim != 2) {
        return Err(CdsError::Dimension {
            what: format!("streamline plot demonstrations ({})", d.source),
            expected: 2,
            got: d.dim,
        });
    }
    let att = model.attractor();
    let (lo, hi) = match demos {
        Some(d) => d.bounding_box(),
        None => {
            let g = model.gmm();
            let mut lo = DVector::from_element(2, f64::INFINITY);
            let mut hi = DVector::from_element(2, f64::NEG_INFINITY);
            for (m, s) in g.means.iter().zip(&g.covariances) {
                for j in 0..2 {
                    let r = 3.0 * s[(j, j)].sqrt();
                    lo[j] = lo[j].min(m[j] + att[j] - r);
                    hi[j] = hi[j].max(m[j] + att[j] + r);
                }
            }
            (lo, hi)
        }
    };
    let (x0, x1) = padded(lo[0].min(att[0]), hi[0].max(att[0]), 1.5);
    let (y0, y1) = padded(lo[1].min(att[1]), hi[1].max(att[1]), 1.5);
    let font = font_available();
    let root = BitMapBackend::new(out, (800, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(out, e))?;
    let mut b = ChartBuilder::on(&root);
    b.margin(20);
    if font {
        b.caption("learned DS: streamlines and demonstrations", ("sans-serif", 22))
            .x_label_area_size(35)
            .y_label_area_size(45);
    }
    let mut chart = b.build_cartesian_2d(x0..x1, y0..y1).map_err(|e| plot_err(out, e))?;
    let mut mesh = chart.configure_mesh();
    if !font {
        mesh.x_labels(0).y_labels(0);
    }
    mesh.draw().map_err(|e| plot_err(out, e))?;
    let n_seed = 20;
    let h = ((x1 - x0).max(y1 - y0)) / 400.0;
    let blue = RGBColor(60, 90, 200);
    let mut v = [0.0; 2];
    for i in 0..n_seed {
        for j in 0..n_seed {
            let mut p =
                [x0 + (i as f64 + 0.5) * (x1 - x0) / n_seed as f64, y0 + (j as f64 + 0.5) * (y1 - y0) / n_seed as f64];
            let mut line = vec![(p[0], p[1])];
            for _ in 0..400 {
                model.velocity_into(&p, &mut v);
                let n = (v[0] * v[0] + v[1] * v[1]).sqrt();
                if !(n > 1e-12) {
                    break;
                }
                p[0] += h * v[0] / n;
                p[1] += h * v[1] / n;
                line.push((p[0], p[1]));
                if (p[0] - att[0]).hypot(p[1] - att[1]) < h {
                    break;
                }
            }
            chart.draw_series(LineSeries::new(line, blue.stroke_width(1))).map_err(|e| plot_err(out, e))?;
        }
    }
    if let Some(d) = demos {
        for demo in &d.demos {
            chart
                .draw_series(demo.x.chunks(2).step_by(5).map(|p| Circle::new((p[0], p[1]), 2, RED.filled())))
                .map_err(|e| plot_err(out, e))?;
        }
    }
    chart
        .draw_series(std::iter::once(Cross::new((att[0], att[1]), 8, BLACK.stroke_width(3))))
        .map_err(|e| plot_err(out, e))?;
    root.present().map_err(|e| plot_err(out, e))
}

/// Points of a plot.
type Series = Vec<(f64, f64)>;

/// What a regression plot shows.
pub enum RegressionSource<'a> {
    /// ξ^i (horizontal) against ξ̇^j (vertical).
    Dynamics(&'a DynamicsModel),
    /// Ψ (horizontal, 1-D) against ξ_slave^j, with optional training pairs `[Ψ; ξ_slave]` (columns).
    Coupling(&'a Coupling, Option<&'a DMatrix<f64>>),
}

/// 2σ ellipse of the (a, b) marginal of component c, as a polyline.
fn ellipse(g: &Gmm, c: usize, a: usize, b: usize, shift: (f64, f64)) -> Vec<(f64, f64)> {
    let s = &g.covariances[c];
    let m = &g.means[c];
    let cov = DMatrix::from_row_slice(2, 2, &[s[(a, a)], s[(a, b)], s[(b, a)], s[(b, b)]]);
    let eig = cov.symmetric_eigen();
    (0..=64)
        .map(|i| {
            let t = i as f64 / 64.0 * std::f64::consts::TAU;
            let u = [
                2.0 * eig.eigenvalues[0].max(0.0).sqrt() * t.cos(),
                2.0 * eig.eigenvalues[1].max(0.0).sqrt() * t.sin(),
            ];
            let p = &eig.eigenvectors * DVector::from_vec(u.to_vec());
            (m[a] + p[0] + shift.0, m[b] + p[1] + shift.1)
        })
        .collect()
}

/// Regression plot like Fig. 10 of seed 002: data, 2σ envelopes of the GMM
/// components and the regression signal.
pub fn plot_regression(
    src: RegressionSource<'_>,
    demos: Option<&DemoSet>,
    input: usize,
    output: usize,
    out: &Path,
) -> Result<()> {
    let (gmm, n_in, shift_in, data, curve): (&Gmm, usize, f64, Series, Series) = match &src {
        RegressionSource::Dynamics(m) => {
            let d = m.dim();
            if input >= d || output >= d {
                return Err(CdsError::InvalidArgument {
                    name: "--input/--output".into(),
                    reason: format!("coordinates must be below {d}"),
                });
            }
            let mut data = Vec::new();
            let mut curve = Vec::new();
            if let Some(set) = demos {
                if set.dim != d {
                    return Err(CdsError::Dimension { what: "plot demonstrations".into(), expected: d, got: set.dim });
                }
                let mut f = vec![0.0; d];
                for (n, demo) in set.demos.iter().enumerate() {
                    let v = set.velocities(n);
                    for i in (0..demo.len()).step_by(3) {
                        let p = demo.point(i, d);
                        data.push((p[input], v[i * d + output]));
                        m.velocity_into(p, &mut f);
                        curve.push((p[input], f[output]));
                    }
                }
            }
            (m.gmm(), d, m.attractor()[input], data, curve)
        }
        RegressionSource::Coupling(c, pairs) => {
            let p = c.gmr().n_in();
            if p != 1 || output >= c.slave_dim() {
                return Err(CdsError::InvalidArgument {
                    name: "--output".into(),
                    reason: format!("needs a 1-D Ψ and an output below {}", c.slave_dim()),
                });
            }
            if let Some(m) = pairs.filter(|m| m.nrows() != 1 + c.slave_dim()) {
                return Err(CdsError::Dimension {
                    what: "plot pairs (Ψ and the slave's columns)".into(),
                    expected: 1 + c.slave_dim(),
                    got: m.nrows(),
                });
            }
            let data: Vec<(f64, f64)> =
                pairs.map(|m| m.column_iter().map(|col| (col[0], col[1 + output])).collect()).unwrap_or_default();
            let g = c.gmm();
            let (lo, hi) =
                g.means.iter().zip(&g.covariances).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (m, s)| {
                    (lo.min(m[0] - 2.5 * s[(0, 0)].sqrt()), hi.max(m[0] + 2.5 * s[(0, 0)].sqrt()))
                });
            // Ψ = ‖·‖ is never negative: the regression is drawn where Ψ can be
            let lo = if matches!(c.psi(), crate::ds::coupling::CouplingFn::Norm) { lo.max(0.0) } else { lo };
            let mut y = vec![0.0; c.slave_dim()];
            let curve = (0..=200)
                .map(|i| {
                    let x = lo + (hi - lo) * i as f64 / 200.0;
                    c.gmr().predict_into(&[x], &mut y);
                    (x, y[output])
                })
                .collect();
            (g, 1, 0.0, data, curve)
        }
    };
    let out_idx = n_in + output;
    let in_idx = if matches!(src, RegressionSource::Coupling(..)) { 0 } else { input };
    let ells: Vec<Vec<(f64, f64)>> =
        (0..gmm.n_components()).map(|c| ellipse(gmm, c, in_idx, out_idx, (shift_in, 0.0))).collect();
    let pts = data.iter().chain(&curve).chain(ells.iter().flatten());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let (x0, x1) = padded(x0, x1, 1.1);
    let (y0, y1) = padded(y0, y1, 1.1);
    let font = font_available();
    let root = BitMapBackend::new(out, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(out, e))?;
    let mut b = ChartBuilder::on(&root);
    b.margin(20);
    if font {
        b.caption("GMM envelopes (2σ), data and regression", ("sans-serif", 22))
            .x_label_area_size(35)
            .y_label_area_size(50);
    }
    let mut chart = b.build_cartesian_2d(x0..x1, y0..y1).map_err(|e| plot_err(out, e))?;
    let mut mesh = chart.configure_mesh();
    if !font {
        mesh.x_labels(0).y_labels(0);
    }
    mesh.draw().map_err(|e| plot_err(out, e))?;
    chart
        .draw_series(data.iter().map(|&p| Circle::new(p, 2, RGBColor(160, 160, 160).filled())))
        .map_err(|e| plot_err(out, e))?;
    for e in ells {
        chart.draw_series(LineSeries::new(e, RGBColor(40, 150, 60).stroke_width(2))).map_err(|e| plot_err(out, e))?;
    }
    match src {
        RegressionSource::Coupling(..) => {
            chart.draw_series(LineSeries::new(curve, BLUE.stroke_width(3))).map_err(|e| plot_err(out, e))?;
        }
        RegressionSource::Dynamics(_) => {
            chart.draw_series(curve.iter().map(|&p| Circle::new(p, 2, BLUE.filled()))).map_err(|e| plot_err(out, e))?;
        }
    }
    root.present().map_err(|e| plot_err(out, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ds::cascade::test_models::{norm_coupling, stable_ds};

    #[test]
    fn plots_are_written_as_png() {
        let dir = std::env::temp_dir().join(format!("cds_plot_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let m = stable_ds(2, 1.0);
        let p = dir.join("s.png");
        plot_streamlines(&m, None, &p).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        let c = norm_coupling(2, 3);
        let q = dir.join("r.png");
        plot_regression(RegressionSource::Coupling(&c, None), None, 0, 1, &q).unwrap();
        assert!(std::fs::metadata(&q).unwrap().len() > 1000);
        assert!(plot_streamlines(&stable_ds(3, 1.0), None, &p).is_err());
    }
}
