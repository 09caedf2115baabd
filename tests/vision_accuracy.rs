//! Accuracy of the stereo pipeline on the MuJoCo-rendered set (tests/data/stereo):
//! a fixated object's 3-D error ≤ 1 mm of its silhouette point at 0.2–0.45 m, and the error
//! growing with the eccentricity (rank correlation; printed as markdown; plotted to
//! target/vision/accuracy_vs_eccentricity.png).
//!
//! Two references: the object's volume centroid, and the "silhouette point" (exact
//! silhouette centroids from MuJoCo's segmentation rendering, triangulated), which is what
//! any blob-centroid method can at best report. Their difference is geometry, not vision:
//! for the 16 cm tall obstacle seen from above the silhouette centroid lies 1–2 cm above
//! the volume centroid (the near top looks bigger and its cap is visible).

#[path = "common_vision/mod.rs"]
mod common;
#[path = "png_check/mod.rs"]
mod png_check;

use cds_reach::vision::{ObjectStatus, PositionEstimate};

struct Row {
    pair: String,
    label: String,
    fixated: bool,
    distance_m: f64,
    eccentricity_px: f64,
    status: ObjectStatus,
    /// vs the volume centroid
    error_mm: Option<f64>,
    /// vs the silhouette point
    silhouette_error_mm: Option<f64>,
    /// reference bias: silhouette point vs volume centroid
    bias_mm: Option<f64>,
    /// right blob centroid vs exact right silhouette centroid
    centroid_error_px: Option<f64>,
    cue: Option<(f64, f64)>,
    ray_gap_mm: Option<f64>,
    confidence: f64,
}

fn rows() -> Vec<Row> {
    let (intrinsics, pairs) = common::load_pairs();
    let mut rows = vec![];
    for pair in &pairs {
        let mut pipeline = common::pipeline();
        let result = pipeline.step(pair.left_view(), pair.right_view(), &pair.left_pose, &pair.right_pose, &intrinsics);
        for est in &result.classes {
            let truth = pair.truth(&est.label);
            if !truth.fully_visible {
                continue;
            }
            let pp = intrinsics.right.principal_point();
            let sil_right = truth.silhouette_right.expect("visible object has a silhouette");
            let fresh = est.position.fresh();
            rows.push(Row {
                pair: pair.name.clone(),
                label: est.label.clone(),
                fixated: pair.fixated_object.as_deref() == Some(est.label.as_str()),
                distance_m: truth.distance_right_m,
                eccentricity_px: (sil_right - pp).norm(),
                status: est.status,
                error_mm: fresh.map(|p| 1000.0 * (p - truth.position).norm()),
                silhouette_error_mm: fresh.zip(truth.silhouette_point).map(|(p, s)| 1000.0 * (p - s).norm()),
                bias_mm: truth.silhouette_point.map(|s| 1000.0 * (s - truth.position).norm()),
                centroid_error_px: est.right.map(|b| (b.centroid - sil_right).norm()),
                cue: est.cue.map(|(l, r)| (l.fill.min(r.fill), l.concentration.min(r.concentration))),
                ray_gap_mm: est.stereo.map(|s| 1000.0 * s.ray_gap_m),
                confidence: est.confidence,
            });
            // never a fresh position without an Ok status
            assert_eq!(est.status.is_ok(), matches!(est.position, PositionEstimate::Fresh(_)));
        }
    }
    rows
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".into(), |v| format!("{v:.digits$}"))
}

#[test]
fn fixated_objects_within_one_millimetre_of_the_silhouette_point_and_error_grows_with_eccentricity() {
    let rows = rows();
    println!("\n| pair | object | fixated | distance m | eccentricity px | status | error vs silhouette point mm | error vs volume centroid mm | (reference bias mm) | centroid error px | ray gap mm | cue fill / conc. | confidence |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        println!(
            "| {} | {} | {} | {:.3} | {:.1} | {} | {} | {} | {} | {} | {} | {} | {:.2} |",
            r.pair,
            r.label,
            if r.fixated { "yes" } else { "" },
            r.distance_m,
            r.eccentricity_px,
            r.status,
            fmt_opt(r.silhouette_error_mm, 1),
            fmt_opt(r.error_mm, 1),
            fmt_opt(r.bias_mm, 1),
            fmt_opt(r.centroid_error_px, 2),
            fmt_opt(r.ray_gap_mm, 2),
            r.cue.map_or("–".into(), |(f, c)| format!("{f:.2} / {c:.2}")),
            r.confidence
        );
    }
    // every fully visible object is found and triangulated
    for r in &rows {
        assert!(r.status.is_ok(), "{} {}: {}", r.pair, r.label, r.status);
    }
    // docs/results/vision.md's claim: a fixated object at 0.2-0.45 m within 1 mm of its silhouette point
    // (the target, a champagne glass, within 1 cm of its volume centroid too)
    let fixated: Vec<_> = rows.iter().filter(|r| r.fixated).collect();
    assert!(fixated.len() >= 4, "the set has fixated objects");
    for r in &fixated {
        assert!((0.19..=0.46).contains(&r.distance_m), "{} at {} m", r.pair, r.distance_m);
        let e = r.silhouette_error_mm.expect("fresh");
        assert!(e <= 1.0, "{} {}: fixated error {e:.2} mm > 1 mm (vs silhouette point)", r.pair, r.label);
        if r.label == "target" {
            let e = r.error_mm.expect("fresh");
            assert!(e <= 10.0, "{} target: fixated error {e:.1} mm > 10 mm (vs volume centroid)", r.pair);
        }
    }
    // the error grows with the eccentricity: rank correlation over every object, and the
    // objects beyond 40 px off the centre err more on average than those within
    let (ecc, err): (Vec<f64>, Vec<f64>) =
        rows.iter().filter_map(|r| r.silhouette_error_mm.map(|e| (r.eccentricity_px, e))).unzip();
    let rho = spearman(&ecc, &err);
    let mean = |far: bool| {
        let v: Vec<f64> = ecc.iter().zip(&err).filter(|(e, _)| (**e >= 40.0) == far).map(|(_, x)| *x).collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    println!("\nSpearman rank correlation of error and eccentricity: {rho:.2} over {} objects; mean error within 40 px {:.2} mm, beyond {:.2} mm", ecc.len(), mean(false), mean(true));
    assert!(rho >= 0.5, "the error does not grow with the eccentricity: Spearman {rho:.2}");
    assert!(mean(true) > 2.0 * mean(false), "beyond 40 px {:.2} mm vs within {:.2} mm", mean(true), mean(false));
    // binned by eccentricity
    let bins = [(0.0, 10.0), (10.0, 40.0), (40.0, 70.0), (70.0, 100.0), (100.0, 200.0)];
    println!("\nError vs the silhouette point, binned by the right-camera eccentricity:\n");
    println!("| eccentricity px | n | mean error mm | max error mm | mean centroid error px |");
    println!("|---|---|---|---|---|");
    for (lo, hi) in bins {
        let sel: Vec<_> = rows
            .iter()
            .filter(|r| r.eccentricity_px >= lo && r.eccentricity_px < hi && r.silhouette_error_mm.is_some())
            .collect();
        if sel.is_empty() {
            continue;
        }
        let errs: Vec<f64> = sel.iter().filter_map(|r| r.silhouette_error_mm).collect();
        let cerr: Vec<f64> = sel.iter().filter_map(|r| r.centroid_error_px).collect();
        println!(
            "| {lo:.0}–{hi:.0} | {} | {:.1} | {:.1} | {:.2} |",
            sel.len(),
            errs.iter().sum::<f64>() / errs.len() as f64,
            errs.iter().cloned().fold(0.0, f64::max),
            cerr.iter().sum::<f64>() / cerr.len() as f64
        );
    }
    plot(&rows);
}

/// Spearman's rank correlation of two equally long samples (ties get their mean rank).
fn spearman(a: &[f64], b: &[f64]) -> f64 {
    fn ranks(v: &[f64]) -> Vec<f64> {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        let mut r = vec![0.0; v.len()];
        let mut k = 0;
        while k < idx.len() {
            let mut m = k;
            while m + 1 < idx.len() && v[idx[m + 1]] == v[idx[k]] {
                m += 1;
            }
            for &i in &idx[k..=m] {
                r[i] = (k + m) as f64 / 2.0;
            }
            k = m + 1;
        }
        r
    }
    let (ra, rb) = (ranks(a), ranks(b));
    let n = ra.len() as f64;
    let (ma, mb) = (ra.iter().sum::<f64>() / n, rb.iter().sum::<f64>() / n);
    let cov: f64 = ra.iter().zip(&rb).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let sa: f64 = ra.iter().map(|x| (x - ma).powi(2)).sum::<f64>().sqrt();
    let sb: f64 = rb.iter().map(|y| (y - mb).powi(2)).sum::<f64>().sqrt();
    cov / (sa * sb)
}

/// Registers a system sans-serif font for the plot's text, if one is installed.
fn register_font() -> bool {
    for path in ["/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf"] {
        if let Ok(bytes) = std::fs::read(path) {
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            if plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, bytes).is_ok() {
                return true;
            }
        }
    }
    false
}

/// Scatter of 3-D error against eccentricity (with text if a system font is found).
fn plot(rows: &[Row]) {
    use plotters::prelude::*;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/vision");
    std::fs::create_dir_all(&dir).expect("target/vision");
    let path = dir.join("accuracy_vs_eccentricity.png");
    let text = register_font();
    let root = BitMapBackend::new(&path, (720, 460)).into_drawing_area();
    root.fill(&WHITE).expect("fill");
    let max_e = rows.iter().map(|r| r.eccentricity_px).fold(10.0, f64::max) * 1.05;
    let max_err = rows.iter().filter_map(|r| r.silhouette_error_mm).fold(1.0, f64::max).max(10.0) * 1.1;
    let mut builder = ChartBuilder::on(&root);
    builder.margin(20).x_label_area_size(if text { 45 } else { 10 }).y_label_area_size(if text { 55 } else { 10 });
    if text {
        builder.caption("3-D error vs eccentricity (rendered stereo pairs)", ("sans-serif", 20));
    }
    let mut chart = builder.build_cartesian_2d(0.0..max_e, 0.0..max_err).expect("chart");
    if text {
        chart
            .configure_mesh()
            .x_desc("eccentricity in the right camera (px)")
            .y_desc("error vs silhouette point (mm)")
            .label_style(("sans-serif", 14))
            .draw()
            .expect("mesh");
    } else {
        chart.configure_mesh().x_labels(0).y_labels(0).draw().expect("mesh");
    }
    let series = [("target", RGBColor(200, 30, 30)), ("obstacle", RGBColor(30, 150, 40))];
    for (label, colour) in series {
        let s =
            chart
                .draw_series(rows.iter().filter(|r| r.label == label).filter_map(|r| {
                    r.silhouette_error_mm.map(|e| Circle::new((r.eccentricity_px, e), 4, colour.filled()))
                }))
                .expect("points");
        if text {
            s.label(label).legend(move |(x, y)| Circle::new((x, y), 4, colour.filled()));
        }
    }
    // the 1 cm requirement
    let line = chart.draw_series(LineSeries::new([(0.0, 10.0), (max_e, 10.0)], BLUE.stroke_width(1))).expect("line");
    if text {
        line.label("10 mm").legend(|(x, y)| PathElement::new([(x - 8, y), (x + 8, y)], BLUE));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE)
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .expect("legend");
    }
    root.present().expect("png");
    drop(chart);
    drop(root);
    // both series are drawn: each object a filled circle of its class's colour
    let png = png_check::Plot::open(&path);
    assert_eq!(png.size(), (720, 460));
    for (label, RGBColor(r, g, b)) in series {
        let n = rows.iter().filter(|row| row.label == label && row.silhouette_error_mm.is_some()).count();
        let px = png.pixels_of([r, g, b]);
        assert!(px >= 20 * n, "{label}: {px} px for {n} points");
    }
    println!(
        "\nplot: {} ({})",
        path.display(),
        if text { "with text" } else { "no font found: x = eccentricity px, y = error mm, blue line 10 mm" }
    );
}

/// Debug drawing: for one fixated and one eccentric pair, the right camera's log-polar
/// image beside its cleaned target and obstacle masks, and the Cartesian image with the
/// back-projected centroids (target ✕ yellow, obstacle ✕ cyan) — target/vision/*.png.
#[test]
fn writes_debug_drawings_of_the_log_polar_stage() {
    use cds_reach::types::Side;
    let (intr, pairs) = common::load_pairs();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/vision");
    std::fs::create_dir_all(&dir).expect("target/vision");
    for name in ["p10", "p13"] {
        let pair = pairs.iter().find(|p| p.name == name).expect("pair");
        let mut p = common::pipeline();
        p.step(pair.left_view(), pair.right_view(), &pair.left_pose, &pair.right_pose, &intr);
        let (rings, wedges) = (p.log_polar_map().rings() as u32, p.log_polar_map().wedges() as u32);
        let (r, g, b) = p.log_polar_planes(Side::Right);
        let mut strip = image::RgbImage::new(3 * rings, wedges);
        for k in 0..(rings * wedges) as usize {
            let (x, y) = ((k as u32) % rings, (k as u32) / rings);
            strip.put_pixel(x, y, image::Rgb([r[k], g[k], b[k]]));
            let t = p.mask(Side::Right, 0)[k] * 255;
            let o = p.mask(Side::Right, 1)[k] * 255;
            strip.put_pixel(rings + x, y, image::Rgb([t, 0, 0]));
            strip.put_pixel(2 * rings + x, y, image::Rgb([0, o, 0]));
        }
        let strip_path = dir.join(format!("{name}_right_log_polar_and_masks.png"));
        strip.save(&strip_path).expect("save");
        // both masks hold their object (red: target, green: obstacle)
        let saved = png_check::Plot::open(&strip_path);
        assert_eq!(saved.size(), (3 * rings, wedges));
        assert!(saved.pixels_of([255, 0, 0]) > 0 && saved.pixels_of([0, 255, 0]) > 0, "{name}: an empty mask");
        let mut cart = image::RgbImage::from_raw(320, 240, pair.right.clone()).expect("image");
        for (est, colour) in p.result().classes.iter().zip([[255u8, 255, 0], [0, 255, 255]]) {
            if let Some(blob) = est.right {
                let (cx, cy) = (blob.centroid.x.round() as i64, blob.centroid.y.round() as i64);
                for d in -6i64..=6 {
                    for (x, y) in [(cx + d, cy + d), (cx + d, cy - d)] {
                        if (0..320).contains(&x) && (0..240).contains(&y) {
                            cart.put_pixel(x as u32, y as u32, image::Rgb(colour));
                        }
                    }
                }
            }
        }
        let path = dir.join(format!("{name}_right_centroids.png"));
        cart.save(&path).expect("save");
        // the saved drawing holds both crosses (13 px per diagonal, 25 with the shared centre)
        let saved = png_check::Plot::open(&path);
        assert_eq!(saved.size(), (320, 240));
        for colour in [[255u8, 255, 0], [0, 255, 255]] {
            assert!(saved.pixels_of(colour) >= 20, "{name}: cross {colour:?} has {} px", saved.pixels_of(colour));
        }
    }
}

/// Centroid noise for studies (`centroid_noise_px`, issue 27: 1–2 px): each centroid moves by
/// a normal draw of the SD asked for, the same seed gives the same estimates, and without it
/// the pipeline is as it was.
#[test]
fn centroid_noise_moves_each_centroid_by_its_sd_and_the_same_seed_repeats_it() {
    let (intrinsics, pairs) = common::load_pairs();
    let pair = &pairs[0];
    let step = |p: &mut cds_reach::vision::StereoPipeline| {
        let r = p.step(pair.left_view(), pair.right_view(), &pair.left_pose, &pair.right_pose, &intrinsics);
        r.classes.iter().map(|c| (c.right.map(|b| b.centroid), c.left.map(|b| b.centroid))).collect::<Vec<_>>()
    };
    let clean = step(&mut common::pipeline());
    let (mut a, mut b) =
        (common::pipeline().with_centroid_noise(1.5, 7), common::pipeline().with_centroid_noise(1.5, 7));
    let mut offsets = Vec::new();
    for _ in 0..400 {
        let (sa, sb) = (step(&mut a), step(&mut b));
        assert_eq!(sa, sb, "the same seed, the same draws");
        for (noisy, exact) in sa.iter().zip(&clean) {
            for (n, e) in [(noisy.0, exact.0), (noisy.1, exact.1)] {
                if let (Some(n), Some(e)) = (n, e) {
                    offsets.extend([n.x - e.x, n.y - e.y]);
                }
            }
        }
    }
    let sd = (offsets.iter().map(|d| d * d).sum::<f64>() / offsets.len() as f64).sqrt();
    assert!(offsets.len() > 1000 && (sd - 1.5).abs() < 0.1, "SD {sd:.3} px over {} offsets", offsets.len());
    assert_eq!(step(&mut common::pipeline().with_centroid_noise(0.0, 7)), clean, "SD 0: no noise");
}
