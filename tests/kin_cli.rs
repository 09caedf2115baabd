//! The `kin` CLI module: JSON output and refusal of bad input.
use cds_reach::cli::kin::{run, FkArgs, IkArgs, KinArgs, KinCommand};
use serde_json::Value;

fn fk(q: &str) -> anyhow::Result<Value> {
    let args = KinArgs { urdf: None, command: KinCommand::Fk(FkArgs { chain: "right_arm".into(), q: q.into() }) };
    Ok(serde_json::from_str(&run(&args)?)?)
}

fn ik(target: &str, rest: Option<&str>) -> anyhow::Result<Value> {
    let args = KinArgs {
        urdf: None,
        command: KinCommand::Ik(IkArgs {
            target: target.into(),
            rest: rest.map(String::from),
            start: None,
            tolerance: 2e-4,
        }),
    };
    Ok(serde_json::from_str(&run(&args)?)?)
}

#[test]
fn fk_by_list_and_by_name_agree_and_print_position_quaternion_and_matrix() {
    let a = fk("0,0,0,-0.5,0.5,0,0.8,0,0,0").unwrap();
    let b = fk(r#"{"r_shoulder_pitch": -0.5, "r_shoulder_roll": 0.5, "r_elbow": 0.8}"#).unwrap();
    assert_eq!(a["pose"], b["pose"]);
    assert_eq!(a["pose"]["frame"], "r_hand");
    assert_eq!(a["pose"]["position"].as_array().unwrap().len(), 3);
    let q: Vec<f64> = a["pose"]["quaternion_wxyz"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert!((q.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-9);
    assert_eq!(a["pose"]["rotation"].as_array().unwrap().len(), 3);
    assert_eq!(a["joints"]["r_elbow"].as_f64(), Some(0.8));
}

#[test]
fn fk_refuses_unknown_joints_nan_and_wrong_lengths() {
    let e = fk(r#"{"r_elbw": 0.3}"#).unwrap_err().to_string();
    assert!(e.contains("r_elbw"), "{e}");
    let e = fk(r#"{"r_elbow": NaN}"#).unwrap_err().to_string();
    assert!(e.contains("JSON") || e.contains("finite"), "{e}");
    let e = fk("nan,0,0,0,0,0,0,0,0,0").unwrap_err().to_string();
    assert!(e.contains("finite"), "{e}");
    let e = fk("0,0,0").unwrap_err().to_string();
    assert!(e.contains("expected 10"), "{e}");
    let e = fk("0,0,x,0,0,0,0,0,0,0").unwrap_err().to_string();
    assert!(e.contains("\"x\""), "{e}");
}

#[test]
fn ik_reports_reached_or_unreachable_with_the_nearest_point() {
    let out = ik("-0.25,0.15,0.05", None).unwrap();
    assert_eq!(out["status"], "reached");
    assert!(out["error_m"].as_f64().unwrap() < 1e-3);
    let out = ik("-1.0,0.15,0.05", Some(r#"{"torso_pitch": 0.1}"#)).unwrap();
    assert_eq!(out["status"], "unreachable");
    assert_eq!(out["nearest"].as_array().unwrap().len(), 3);
    assert!(ik("nan,0,0", None).is_err());
    assert!(ik("0,0", None).is_err());
    assert!(
        ik("0,0,0", Some(r#"{"bogus": 1}"#)).unwrap_err().to_string().contains("bogus")
            || format!("{:#}", ik("0,0,0", Some(r#"{"bogus": 1}"#)).unwrap_err()).contains("bogus")
    );
}

#[test]
fn committed_urdf_is_what_the_generator_produces() {
    let dir = env!("CARGO_MANIFEST_DIR");
    // the project's venv (launch_scripts/setup.sh), not whichever python3 the machine has
    let out = std::process::Command::new(format!("{dir}/.venv/bin/python"))
        .arg(format!("{dir}/urdf/gen_icub_urdf.py"))
        .output()
        .expect("the venv's python for urdf/gen_icub_urdf.py (run launch_scripts/setup.sh)");
    assert!(out.status.success());
    let committed = std::fs::read_to_string(format!("{dir}/urdf/icub.urdf")).unwrap();
    assert!(String::from_utf8_lossy(&out.stdout) == committed, "urdf/icub.urdf is stale: re-run the generator");
}
