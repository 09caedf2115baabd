//! Equivalence of our GMR (eq. 5–6 of seed 002) with the `gmr` Python package:
//! the same GMM parameters must give the same regression to ≤ 1e-9 relative.
//! Runs `tests/peers/gmr_peer.py` with the checkout's `.venv` Python.

use std::io::Write;
use std::process::{Command, Stdio};

use cds_reach::ds::gmm::Gmm;
use cds_reach::ds::gmr::Gmr;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn python() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/.venv/bin/python").to_string()
}

fn random_gmm(k: usize, d: usize, rng: &mut ChaCha8Rng) -> Gmm {
    let mut priors: Vec<f64> = (0..k).map(|_| rng.random_range(0.2..1.0)).collect();
    let s: f64 = priors.iter().sum();
    priors.iter_mut().for_each(|p| *p /= s);
    let means = (0..k).map(|_| DVector::from_fn(d, |_, _| rng.random_range(-5.0..5.0))).collect();
    let covs = (0..k)
        .map(|_| {
            let m = DMatrix::from_fn(d, d, |_, _| rng.random_range(-1.0..1.0));
            let c = &m * m.transpose() + DMatrix::identity(d, d) * 0.2;
            (&c + c.transpose()) * 0.5
        })
        .collect();
    Gmm::new(priors, means, covs, "random").unwrap()
}

fn peer(gmm: &Gmm, inputs: &[usize], points: &[Vec<f64>]) -> (Vec<usize>, Vec<Vec<f64>>) {
    let req = serde_json::json!({
        "priors": gmm.priors,
        "means": gmm.means.iter().map(|m| m.iter().copied().collect::<Vec<_>>()).collect::<Vec<_>>(),
        "covariances": gmm.covariances.iter().map(|c| (0..c.nrows()).map(|r| (0..c.ncols()).map(|q| c[(r, q)]).collect::<Vec<_>>()).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "inputs": inputs,
        "points": points,
    });
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/peers/gmr_peer.py");
    let mut child = Command::new(python())
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run {} (run launch_scripts/setup.sh): {e}", python()));
    child.stdin.take().unwrap().write_all(req.to_string().as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "peer failed: {}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let outputs = v["outputs"].as_array().unwrap().iter().map(|x| x.as_u64().unwrap() as usize).collect();
    let preds = v["predictions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|row| row.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
        .collect();
    (outputs, preds)
}

#[test]
fn gmr_matches_the_gmr_python_package() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    // (K, D, inputs): dynamics-like 2→2 with K = 7, a 1→9 coupling-like split, a non-contiguous split.
    let cases: Vec<(usize, usize, Vec<usize>)> =
        vec![(7, 4, vec![0, 1]), (3, 10, vec![0]), (5, 7, vec![1, 4, 6]), (7, 6, vec![0, 1, 2])];
    let mut worst = 0.0f64;
    for (k, d, inputs) in cases {
        let gmm = random_gmm(k, d, &mut rng);
        let points: Vec<Vec<f64>> = (0..50)
            .map(|i| {
                // Mostly near the data, a few farther out (still where densities do not underflow in numpy).
                let spread = if i % 10 == 0 { 12.0 } else { 4.0 };
                inputs.iter().map(|_| rng.random_range(-spread..spread)).collect()
            })
            .collect();
        let (outputs, reference) = peer(&gmm, &inputs, &points);
        let gmr = Gmr::new(&gmm, &inputs, &outputs).unwrap();
        for (x, r) in points.iter().zip(&reference) {
            let y = gmr.predict_checked(x).unwrap();
            let rv = DVector::from_column_slice(r);
            let rel = (&y - &rv).norm() / rv.norm().max(1e-12);
            worst = worst.max(rel);
            assert!(rel <= 1e-9, "K={k} D={d} inputs={inputs:?} x={x:?}: ours {y} vs gmr {rv} (relative {rel:e})");
        }
    }
    eprintln!("worst relative difference to gmr: {worst:e}");
}
