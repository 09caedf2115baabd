//! Criterion benchmark of the vision core on the committed rendered pairs
//! (tests/data/stereo): the whole stereo step per pair, and its stages for one camera.
//! The OpenCV peer (`tests/peers/opencv_peer.py`) times the same pipeline on the same images.
//! Plots are off: the `ab_glyph` feature of plotters (for the accuracy plot) makes
//! criterion's own plots panic without a registered font.

#[path = "../tests/common_vision/mod.rs"]
mod common;

use std::hint::black_box;

use cds_reach::vision::colour_class::ColourClassifier;
use cds_reach::vision::components::Components;
use cds_reach::vision::log_polar::LogPolarMap;
use cds_reach::vision::morphology::Morphology;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let (intr, pairs) = common::load_pairs();
    let config = common::config();
    let mut pipeline = common::pipeline();

    let mut g = c.benchmark_group("stereo_pipeline");
    // one rendered pair per iteration, cycling through all of them (cue every 4th cycle)
    let mut k = 0usize;
    g.bench_function("step_per_pair", |b| {
        b.iter(|| {
            let p = &pairs[k % pairs.len()];
            k += 1;
            black_box(pipeline.step(p.left_view(), p.right_view(), &p.left_pose, &p.right_pose, &intr));
        })
    });
    // the same without the size cue (no known sizes): what the cue costs
    let mut no_cue = config.clone();
    no_cue.classes.iter_mut().for_each(|c| c.known_size = None);
    let mut pipeline_no_cue = cds_reach::vision::StereoPipeline::new(no_cue).expect("pipeline");
    let mut k = 0usize;
    g.bench_function("step_per_pair_without_cue", |b| {
        b.iter(|| {
            let p = &pairs[k % pairs.len()];
            k += 1;
            black_box(pipeline_no_cue.step(p.left_view(), p.right_view(), &p.left_pose, &p.right_pose, &intr));
        })
    });
    // one pair over and over (images hot in cache, as in the node right after receiving)
    let p10 = &pairs[10];
    let mut pipeline_one = common::pipeline();
    g.bench_function("step_same_pair_p10", |b| {
        b.iter(|| {
            black_box(pipeline_one.step(p10.left_view(), p10.right_view(), &p10.left_pose, &p10.right_pose, &intr));
        })
    });
    g.finish();

    // stages, one camera, pair p10
    let pair = &pairs[10];
    let view = pair.right_view();
    let mut map = LogPolarMap::new(320, 240, &config.log_polar).expect("map");
    let n = map.len();
    let (mut r, mut gp, mut bp) = (vec![0u8; n], vec![0u8; n], vec![0u8; n]);
    let mut mask = vec![0u8; n];
    let classifier = ColourClassifier::new(&config.classes[0], 0).expect("class");
    let mut morph = Morphology::new(map.wedges(), map.rings());
    let mut comps = Components::new(map.wedges(), map.rings());
    let weights = map.blob_weights();
    let mut g = c.benchmark_group("stage_one_camera_one_class");
    g.bench_function("log_polar_sample", |b| b.iter(|| map.sample_planes(black_box(&view), &mut r, &mut gp, &mut bp)));
    g.bench_function("classify", |b| b.iter(|| classifier.classify_planes(black_box(&r), &gp, &bp, &mut mask)));
    classifier.classify_planes(&r, &gp, &bp, &mut mask);
    let raw = mask.clone();
    g.bench_function("open_close", |b| {
        b.iter(|| {
            mask.copy_from_slice(&raw);
            morph.open_close(black_box(&mut mask), config.morphology)
        })
    });
    morph.open_close(&mut mask, config.morphology);
    g.bench_function("components_biggest_blob", |b| b.iter(|| comps.biggest_blob(black_box(&mask), &weights, 20.0)));
    g.finish();

    // the same two steps with imageproc (no angle wrap, unweighted, allocating per call)
    let mut g = c.benchmark_group("imageproc_one_camera_one_class");
    let gray =
        image::GrayImage::from_raw(map.rings() as u32, map.wedges() as u32, raw.iter().map(|&v| v * 255).collect())
            .expect("gray");
    g.bench_function("open_close", |b| {
        b.iter(|| {
            let o = imageproc::morphology::open(black_box(&gray), imageproc::distance_transform::Norm::LInf, 1);
            imageproc::morphology::close(&o, imageproc::distance_transform::Norm::LInf, 1)
        })
    });
    let cleaned = {
        let o = imageproc::morphology::open(&gray, imageproc::distance_transform::Norm::LInf, 1);
        imageproc::morphology::close(&o, imageproc::distance_transform::Norm::LInf, 1)
    };
    g.bench_function("connected_components", |b| {
        b.iter(|| {
            imageproc::region_labelling::connected_components(
                black_box(&cleaned),
                imageproc::region_labelling::Connectivity::Eight,
                image::Luma([0u8]),
            )
        })
    });
    g.finish();
}

/// Same-run comparison with the OpenCV peer: best of 30 passes over all pairs, per pair,
/// for both (the peer's method), on the core this process is pinned to (children inherit
/// the affinity: run under `taskset -c 0`).
fn side_by_side(_c: &mut Criterion) {
    let (intr, pairs) = common::load_pairs();
    let mut pipeline = common::pipeline();
    let mut best = f64::INFINITY;
    for _ in 0..30 {
        let t0 = std::time::Instant::now();
        for p in &pairs {
            black_box(pipeline.step(p.left_view(), p.right_view(), &p.left_pose, &p.right_pose, &intr));
        }
        best = best.min(t0.elapsed().as_secs_f64() / pairs.len() as f64);
    }
    println!("\nside by side (best of 30 passes over {} pairs, one thread):", pairs.len());
    println!("  Rust   pipeline: {:.3} ms per pair", 1e3 * best);
    let python = std::env::var_os("CDS_REACH_PYTHON")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python"));
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/peers/opencv_peer.py");
    match std::process::Command::new(&python).arg(&script).args(["--repeat", "30"]).output() {
        Ok(out) if out.status.success() => {
            let text = String::from_utf8_lossy(&out.stdout);
            let summary = text.lines().last().and_then(|l| serde_json::from_str::<serde_json::Value>(l).ok());
            match summary.as_ref().and_then(|s| s["summary"]["best_ms_per_pair"].as_f64()) {
                Some(ms) => {
                    println!(
                        "  OpenCV pipeline: {ms:.3} ms per pair ({})",
                        summary.as_ref().map_or("", |s| s["summary"]["opencv"].as_str().unwrap_or(""))
                    );
                    println!("  ratio OpenCV / Rust: {:.1}", ms / (1e3 * best));
                    print!("{}", String::from_utf8_lossy(&out.stderr));
                }
                None => println!("  OpenCV peer printed no summary"),
            }
        }
        Ok(out) => println!("  OpenCV peer failed: {}", String::from_utf8_lossy(&out.stderr)),
        Err(e) => println!("  OpenCV peer not run ({}: {e})", python.display()),
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots().sample_size(50).measurement_time(std::time::Duration::from_secs(3)).warm_up_time(std::time::Duration::from_secs(1));
    targets = bench, side_by_side
}
criterion_main!(benches);
