//! Bad input never panics and never yields a stale position presented as fresh: wrong
//! encoding, wrong size or step, truncated data, all-black and one-colour images, no blob,
//! blobs that disagree between the cameras, impossible camera poses, and random garbage.

#[path = "common_vision/mod.rs"]
mod common;

use cds_reach::types::Side;
use cds_reach::vision::error::ImageError;
use cds_reach::vision::error::TriangulationError;
use cds_reach::vision::{ImageView, ObjectStatus, PositionEstimate, StereoResult};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};

/// Every class: Ok ⇔ Fresh position, and a held position is never newer than the step.
fn assert_consistent(result: &StereoResult) {
    for c in &result.classes {
        assert_eq!(c.status.is_ok(), matches!(c.position, PositionEstimate::Fresh(_)), "{}: {}", c.label, c.status);
        if let PositionEstimate::Held { age_cycles, .. } = c.position {
            assert!(age_cycles >= 1, "held position of this very step");
        }
        if !c.status.is_ok() {
            assert_eq!(c.confidence, 0.0);
        }
        assert!(c.confidence.is_finite() && (0.0..=1.0).contains(&c.confidence));
    }
}

fn statuses(result: &StereoResult) -> Vec<ObjectStatus> {
    result.classes.iter().map(|c| c.status).collect()
}

/// A good step first (so there is an agreed position to hold), then `f`.
fn after_a_good_step(
    f: impl FnOnce(
        &mut cds_reach::vision::StereoPipeline,
        &common::Pair,
        &cds_reach::vision::triangulation::StereoIntrinsics,
    ),
) {
    let (intr, pairs) = common::load_pairs();
    let pair = pairs.iter().find(|p| p.name == "p15").expect("p15: both objects fully visible");
    let mut p = common::pipeline();
    let r = p.step(pair.left_view(), pair.right_view(), &pair.left_pose, &pair.right_pose, &intr);
    assert!(r.classes.iter().all(|c| c.status.is_ok()), "{:?}", statuses(r));
    f(&mut p, pair, &intr);
}

#[test]
fn wrong_encoding_size_step_and_truncation_are_bad_images_holding_the_last_position() {
    after_a_good_step(|p, pair, intr| {
        let agreed: Vec<_> = p.result().classes.iter().map(|c| c.position.fresh().expect("fresh")).collect();
        type Case<'a> = (Result<ImageView<'a>, ImageError>, fn(&ImageError) -> bool);
        let bad_views: Vec<Case<'_>> = vec![
            (ImageView::rgb8("bgr8", 320, 240, 960, &pair.left), |e| {
                matches!(e, ImageError::UnsupportedEncoding { .. })
            }),
            (ImageView::rgb8("rgb8", 320, 240, 959, &pair.left), |e| matches!(e, ImageError::StepTooSmall { .. })),
            (ImageView::rgb8("rgb8", 320, 240, 960, &pair.left[..1000]), |e| matches!(e, ImageError::Truncated { .. })),
            (ImageView::rgb8("rgb8", 160, 480, 480, &pair.left), |e| matches!(e, ImageError::WrongSize { .. })),
            (ImageView::rgb8("rgb8", 0, 240, 960, &pair.left), |e| matches!(e, ImageError::Empty { .. })),
        ];
        for (k, (view, is_expected)) in bad_views.into_iter().enumerate() {
            let r = p.step_frames(view, Ok(pair.right_view()), &pair.left_pose, &pair.right_pose, intr);
            assert_consistent(r);
            assert!(r.left_image.as_ref().is_err_and(is_expected), "case {k}: {:?}", r.left_image);
            for (c, agreed) in r.classes.iter().zip(&agreed) {
                assert!(matches!(c.status, ObjectStatus::BadImage { camera: Side::Left, .. }), "{}", c.status);
                assert_eq!(c.status.code(), 6);
                assert!(c.status.to_string().starts_with("bad left image"), "{}", c.status);
                match c.position {
                    PositionEstimate::Held { position, age_cycles } => {
                        assert_eq!(position, *agreed);
                        assert_eq!(age_cycles, k as u64 + 1);
                    }
                    other => panic!("{other:?}"),
                }
                // the right camera still gives the gaze its retinal error
                assert!(c.right.is_some() && c.retinal_error_px.is_some() && c.left.is_none());
            }
        }
        // a bad right image names the right camera
        let r = p.step_frames(
            Ok(pair.left_view()),
            ImageView::rgb8("mono8", 320, 240, 320, &pair.right),
            &pair.left_pose,
            &pair.right_pose,
            intr,
        );
        assert!(r.classes.iter().all(|c| matches!(c.status, ObjectStatus::BadImage { camera: Side::Right, .. })));
        assert!(r.classes.iter().all(|c| c.retinal_error_px.is_none()));
        assert_consistent(r);
        // and a good frame afterwards is fresh again
        let r = p.step(pair.left_view(), pair.right_view(), &pair.left_pose, &pair.right_pose, intr);
        assert!(r.classes.iter().all(|c| c.status.is_ok()), "{:?}", statuses(r));
    });
}

#[test]
fn all_black_grey_and_one_colour_images() {
    after_a_good_step(|p, pair, intr| {
        let black = vec![0u8; 320 * 240 * 3];
        let grey = vec![128u8; 320 * 240 * 3];
        for img in [&black, &grey] {
            let v = ImageView::packed(320, 240, img).expect("view");
            let r = p.step(v, v, &pair.left_pose, &pair.right_pose, intr);
            assert_consistent(r);
            assert!(r.classes.iter().all(|c| c.status == ObjectStatus::NotSeen && c.status.code() == 1));
            assert!(r.classes.iter().all(|c| matches!(c.position, PositionEstimate::Held { .. })));
            assert!(r.classes.iter().all(|c| c.left.is_none() && c.right.is_none() && !c.fixated));
        }
        // all red: the whole field of view is one "target" blob at the image centre in both
        // cameras; it triangulates at the fixation point, but the size cue refuses it
        let red: Vec<u8> = (0..320 * 240).flat_map(|_| [200u8, 20, 20]).collect();
        let v = ImageView::packed(320, 240, &red).expect("view");
        let r = p.step(v, v, &pair.left_pose, &pair.right_pose, intr);
        assert_consistent(r);
        let target = &r.classes[0];
        assert!(matches!(target.status, ObjectStatus::CueDisagreement { .. }), "{}", target.status);
        assert_eq!(target.status.code(), 5);
        assert!(matches!(target.position, PositionEstimate::Held { age_cycles: 3, .. }), "{:?}", target.position);
        assert_eq!(r.classes[1].status, ObjectStatus::NotSeen);
        // the cue keeps refusing on the following cycles (re-checked every cycle while it disagrees)
        for _ in 0..5 {
            let r = p.step(v, v, &pair.left_pose, &pair.right_pose, intr);
            assert!(matches!(r.classes[0].status, ObjectStatus::CueDisagreement { .. }));
            assert!(r.classes[0].cue.is_some());
            assert_consistent(r);
        }
    });
}

#[test]
fn no_blob_in_one_camera_is_seen_one_camera_only() {
    after_a_good_step(|p, pair, intr| {
        let grey = vec![128u8; 320 * 240 * 3];
        let g = ImageView::packed(320, 240, &grey).expect("view");
        let r = p.step(g, pair.right_view(), &pair.left_pose, &pair.right_pose, intr);
        assert_consistent(r);
        for c in &r.classes {
            assert_eq!(c.status, ObjectStatus::SeenOneCamera(Side::Right));
            assert_eq!(c.status.code(), 2);
            assert!(c.retinal_error_px.is_some());
        }
        let r = p.step(pair.left_view(), g, &pair.left_pose, &pair.right_pose, intr);
        assert!(r
            .classes
            .iter()
            .all(|c| c.status == ObjectStatus::SeenOneCamera(Side::Left) && c.retinal_error_px.is_none()));
        assert_consistent(r);
    });
}

#[test]
fn blobs_that_disagree_between_the_cameras() {
    after_a_good_step(|p, pair, intr| {
        // the right image shifted down by 40 rows: vertical disparity no real point has
        let mut shifted = vec![90u8; 320 * 240 * 3];
        shifted[40 * 960..].copy_from_slice(&pair.right[..200 * 960]);
        let v = ImageView::packed(320, 240, &shifted).expect("view");
        let r = p.step(pair.left_view(), v, &pair.left_pose, &pair.right_pose, intr);
        assert_consistent(r);
        for c in &r.classes {
            assert!(
                matches!(c.status, ObjectStatus::CamerasDisagree { ray_gap_m } if ray_gap_m > 0.02),
                "{}",
                c.status
            );
            assert_eq!(c.status.code(), 3);
            assert!(c.stereo.is_some(), "the refused triangulation is kept for diagnostics");
        }
        // the right image shifted sideways: a horizontal disparity that moves the point far
        // off in depth; the area plausibility triggers the size cue at once, which refuses
        for shift in [-60i64, 60] {
            let mut moved = vec![90u8; 320 * 240 * 3];
            for y in 0..240usize {
                for x in 0..320i64 {
                    let sx = x - shift;
                    if (0..320).contains(&sx) {
                        let (d, s) = ((y * 320 + x as usize) * 3, (y * 320 + sx as usize) * 3);
                        moved[d..d + 3].copy_from_slice(&pair.right[s..s + 3]);
                    }
                }
            }
            let v = ImageView::packed(320, 240, &moved).expect("view");
            let r = p.step(pair.left_view(), v, &pair.left_pose, &pair.right_pose, intr);
            assert_consistent(r);
            for c in &r.classes {
                assert!(
                    matches!(
                        c.status,
                        ObjectStatus::CueDisagreement { .. }
                            | ObjectStatus::CamerasDisagree { .. }
                            | ObjectStatus::NoTriangulation(TriangulationError::BehindCamera { .. })
                    ),
                    "shift {shift}: {} {}",
                    c.label,
                    c.status
                );
            }
        }
    });
}

#[test]
fn camera_poses_that_make_triangulation_impossible() {
    after_a_good_step(|p, pair, intr| {
        let (l, r) = (pair.left_view(), pair.right_view());
        // both cameras at the same place
        let res = p.step(l, r, &pair.right_pose, &pair.right_pose, intr);
        assert_consistent(res);
        assert!(res
            .classes
            .iter()
            .all(|c| matches!(c.status, ObjectStatus::NoTriangulation(TriangulationError::NoBaseline { .. }))
                && c.status.code() == 4));
        // a pose with NaN (e.g. no joint state yet)
        let mut nan = pair.left_pose;
        nan.translation.vector.x = f64::NAN;
        let res = p.step(l, r, &nan, &pair.right_pose, intr);
        assert!(res.classes.iter().all(|c| c.status == ObjectStatus::NoTriangulation(TriangulationError::NonFinite)));
        assert_consistent(res);
        // the left camera turned 180° about its optical... about the vertical: looks backward
        let turned = pair.left_pose * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI);
        let res = p.step(l, r, &turned, &pair.right_pose, intr);
        assert_consistent(res);
        assert!(res
            .classes
            .iter()
            .all(|c| matches!(c.status, ObjectStatus::NoTriangulation(_) | ObjectStatus::CamerasDisagree { .. })));
        // parallel optical axes 1 km apart... parallel rays: both cameras looking along −x
        let fwd = UnitQuaternion::face_towards(&Vector3::new(-1.0, 0.0, 0.0), &Vector3::new(0.0, 0.0, -1.0));
        let lp = Isometry3::from_parts(Translation3::new(0.0, -0.034, 0.3), fwd);
        let rp = Isometry3::from_parts(Translation3::new(0.0, 0.034, 0.3), fwd);
        let centre_red: Vec<u8> = {
            let mut d = vec![128u8; 320 * 240 * 3];
            for y in 110..130 {
                for x in 150..170 {
                    d[(y * 320 + x) * 3..][..3].copy_from_slice(&[200, 20, 20]);
                }
            }
            d
        };
        let v = ImageView::packed(320, 240, &centre_red).expect("view");
        let res = p.step(v, v, &lp, &rp, intr);
        assert!(
            matches!(res.classes[0].status, ObjectStatus::NoTriangulation(TriangulationError::ParallelRays { .. })),
            "{}",
            res.classes[0].status
        );
        assert_eq!(res.classes[0].status.code(), 3);
        assert_consistent(res);
        // bad intrinsics
        let mut bad = *intr;
        bad.left.fy = -1.0;
        let res = p.step(l, r, &pair.left_pose, &pair.right_pose, &bad);
        assert!(res
            .classes
            .iter()
            .all(|c| c.status == ObjectStatus::NoTriangulation(TriangulationError::BadIntrinsics)));
        assert_consistent(res);
    });
}

#[test]
fn random_garbage_never_panics_and_is_never_fresh_without_ok() {
    let (intr, pairs) = common::load_pairs();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let mut p = common::pipeline();
    let mut buf = vec![0u8; 400 * 300 * 3];
    for step in 0..300 {
        let pair = &pairs[step % pairs.len()];
        let kind = rng.random_range(0..6);
        match kind {
            0 => rng.fill(&mut buf[..]),
            1 => {
                // blocks of random saturated colours
                buf.fill(0);
                for _ in 0..rng.random_range(0..12) {
                    let (x0, y0) = (rng.random_range(0..320usize), rng.random_range(0..240usize));
                    let (w, h) = (rng.random_range(1..120usize), rng.random_range(1..120usize));
                    let c = [[220, 10, 10], [10, 200, 10], [10, 10, 200], [255, 255, 255]][rng.random_range(0..4)];
                    for y in y0..(y0 + h).min(240) {
                        for x in x0..(x0 + w).min(320) {
                            buf[(y * 320 + x) * 3..][..3].copy_from_slice(&c);
                        }
                    }
                }
            }
            _ => buf[..pair.right.len()].copy_from_slice(&pair.right),
        }
        let (w, h) =
            if rng.random_bool(0.1) { (rng.random_range(0..400), rng.random_range(0..300)) } else { (320, 240) };
        let step_bytes = if rng.random_bool(0.1) { rng.random_range(0..1300) } else { w as usize * 3 };
        let len = if rng.random_bool(0.1) { rng.random_range(0..buf.len()) } else { buf.len() };
        let encoding = if rng.random_bool(0.05) { "rgba8" } else { "rgb8" };
        let right = ImageView::rgb8(encoding, w, h, step_bytes, &buf[..len]);
        let mut lp = pair.left_pose;
        if rng.random_bool(0.1) {
            lp.translation.vector +=
                Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        }
        if rng.random_bool(0.03) {
            lp.translation.vector.z = [f64::NAN, f64::INFINITY, 1e300][rng.random_range(0..3)];
        }
        let r = p.step_frames(Ok(pair.left_view()), right, &lp, &pair.right_pose, &intr);
        assert_consistent(r);
        for c in &r.classes {
            if let Some(pos) = c.position.fresh() {
                assert!(pos.coords.iter().all(|v| v.is_finite()));
            }
            let _ = c.status.to_string();
        }
    }
}
