//! Every serde mirror has exactly the fields of its `.msg` definition (names, order,
//! element types, array kinds), recursively. Custom types are checked against
//! `msgs/msg/*.msg`; standard ones against the Jazzy definitions installed in `.venv`.

use cds_reach::msgs::msg_def::{Arity, BaseType, MsgResolver};
use cds_reach::msgs::{self, RosMessage};
use serde_reflection::{ContainerFormat, Format, Registry, Tracer, TracerConfig};

fn primitive_format(ros: &str) -> Option<Format> {
    Some(match ros {
        "bool" => Format::Bool,
        "byte" | "uint8" | "char" => Format::U8,
        "int8" => Format::I8,
        "int16" => Format::I16,
        "uint16" => Format::U16,
        "int32" => Format::I32,
        "uint32" => Format::U32,
        "int64" => Format::I64,
        "uint64" => Format::U64,
        "float32" => Format::F32,
        "float64" => Format::F64,
        "string" | "wstring" => Format::Str,
        _ => return None,
    })
}

/// Compares the traced container `rust_name` with the definition of `pkg/name`.
fn compare(registry: &Registry, resolver: &MsgResolver, rust_name: &str, pkg: &str, name: &str) -> Result<(), String> {
    let def = resolver.definition(pkg, name).map_err(|e| e.to_string())?;
    let Some(ContainerFormat::Struct(fields)) = registry.get(rust_name) else {
        return Err(format!("{rust_name}: not a struct in the trace"));
    };
    let rust_fields: Vec<_> = fields.iter().map(|f| f.name.as_str()).collect();
    let ros_fields: Vec<_> = def.fields.iter().map(|f| f.name.as_str()).collect();
    if rust_fields != ros_fields {
        return Err(format!("{pkg}/{name}: fields {rust_fields:?} != .msg {ros_fields:?}"));
    }
    for (rf, mf) in fields.iter().zip(&def.fields) {
        let elem = match (&mf.arity, &rf.value) {
            (Arity::Scalar, f) => f.clone(),
            (Arity::Fixed(n), Format::TupleArray { content, size }) if size == n => (**content).clone(),
            (Arity::Unbounded | Arity::Bounded(_), Format::Seq(inner)) => (**inner).clone(),
            (Arity::Unbounded | Arity::Bounded(_), Format::Bytes) => Format::U8,
            (a, f) => return Err(format!("{pkg}/{name}.{}: arity {a:?} but mirror is {f:?}", mf.name)),
        };
        match &mf.base {
            BaseType::Primitive(p) => {
                let want = primitive_format(p).ok_or(format!("unknown primitive {p}"))?;
                if elem != want {
                    return Err(format!("{pkg}/{name}.{}: {p} but mirror is {elem:?}", mf.name));
                }
            }
            BaseType::Message { package, name: sub } => match elem {
                Format::TypeName(rust_sub) => compare(registry, resolver, &rust_sub, package, sub)?,
                other => return Err(format!("{pkg}/{name}.{}: {package}/{sub} but mirror is {other:?}", mf.name)),
            },
        }
    }
    Ok(())
}

fn check<T: RosMessage + serde::de::DeserializeOwned>(errors: &mut Vec<String>) {
    let mut tracer = Tracer::new(TracerConfig::default());
    let (format, _) = match tracer.trace_simple_type::<T>() {
        Ok(x) => x,
        Err(e) => {
            errors.push(format!("{}: cannot trace: {e}", T::ros_name()));
            return;
        }
    };
    let registry = match tracer.registry() {
        Ok(r) => r,
        Err(e) => {
            errors.push(format!("{}: {e}", T::ros_name()));
            return;
        }
    };
    let Format::TypeName(rust_name) = format else {
        errors.push(format!("{}: top level is not a named struct", T::ros_name()));
        return;
    };
    if let Err(e) = compare(&registry, &MsgResolver::from_env(), &rust_name, T::PACKAGE, T::NAME) {
        errors.push(e);
    }
}

#[test]
fn mirrors_match_msg_definitions() {
    let mut errors = Vec::new();
    check::<msgs::builtin_interfaces::Time>(&mut errors);
    check::<msgs::builtin_interfaces::Duration>(&mut errors);
    check::<msgs::std_msgs::Header>(&mut errors);
    check::<msgs::std_msgs::StringMsg>(&mut errors);
    check::<msgs::std_msgs::ColorRGBA>(&mut errors);
    check::<msgs::rosgraph_msgs::Clock>(&mut errors);
    check::<msgs::rcl_interfaces::Log>(&mut errors);
    check::<msgs::geometry_msgs::Point>(&mut errors);
    check::<msgs::geometry_msgs::Vector3>(&mut errors);
    check::<msgs::geometry_msgs::Quaternion>(&mut errors);
    check::<msgs::geometry_msgs::Pose>(&mut errors);
    check::<msgs::geometry_msgs::PoseStamped>(&mut errors);
    check::<msgs::geometry_msgs::PointStamped>(&mut errors);
    check::<msgs::geometry_msgs::Transform>(&mut errors);
    check::<msgs::geometry_msgs::TransformStamped>(&mut errors);
    check::<msgs::tf2_msgs::TFMessage>(&mut errors);
    check::<msgs::std_msgs::MultiArrayDimension>(&mut errors);
    check::<msgs::std_msgs::MultiArrayLayout>(&mut errors);
    check::<msgs::std_msgs::Float64MultiArray>(&mut errors);
    check::<msgs::trajectory_msgs::JointTrajectoryPoint>(&mut errors);
    check::<msgs::trajectory_msgs::JointTrajectory>(&mut errors);
    check::<msgs::sensor_msgs::JointState>(&mut errors);
    check::<msgs::sensor_msgs::Image>(&mut errors);
    check::<msgs::sensor_msgs::CompressedImage>(&mut errors);
    check::<msgs::sensor_msgs::RegionOfInterest>(&mut errors);
    check::<msgs::sensor_msgs::CameraInfo>(&mut errors);
    check::<msgs::visualization_msgs::UVCoordinate>(&mut errors);
    check::<msgs::visualization_msgs::MeshFile>(&mut errors);
    check::<msgs::visualization_msgs::Marker>(&mut errors);
    check::<msgs::visualization_msgs::MarkerArray>(&mut errors);
    check::<msgs::cds_reach_msgs::DsState>(&mut errors);
    check::<msgs::cds_reach_msgs::ObjectEstimate>(&mut errors);
    check::<msgs::cds_reach_msgs::ObjectEstimates>(&mut errors);
    check::<msgs::cds_reach_msgs::ObstacleTag>(&mut errors);
    check::<msgs::cds_reach_msgs::ObstacleTags>(&mut errors);
    check::<msgs::cds_reach_msgs::TaskSegment>(&mut errors);
    check::<msgs::cds_reach_msgs::SimGroundTruth>(&mut errors);
    check::<msgs::cds_reach_msgs::Perturbation>(&mut errors);
    assert!(errors.is_empty(), "mirrors drifted:\n{}", errors.join("\n"));
}

#[test]
fn marker_constants_match_the_msg_definition() {
    use msgs::visualization_msgs::Marker;
    let def = MsgResolver::from_env().definition("visualization_msgs", "Marker").expect("Marker.msg");
    let mirrored = [
        ("ARROW", Marker::ARROW),
        ("CUBE", Marker::CUBE),
        ("SPHERE", Marker::SPHERE),
        ("CYLINDER", Marker::CYLINDER),
        ("LINE_STRIP", Marker::LINE_STRIP),
        ("LINE_LIST", Marker::LINE_LIST),
        ("CUBE_LIST", Marker::CUBE_LIST),
        ("SPHERE_LIST", Marker::SPHERE_LIST),
        ("POINTS", Marker::POINTS),
        ("TEXT_VIEW_FACING", Marker::TEXT_VIEW_FACING),
        ("MESH_RESOURCE", Marker::MESH_RESOURCE),
        ("TRIANGLE_LIST", Marker::TRIANGLE_LIST),
        ("ARROW_STRIP", Marker::ARROW_STRIP),
        ("ADD", Marker::ADD),
        ("MODIFY", Marker::MODIFY),
        ("DELETE", Marker::DELETE),
        ("DELETEALL", Marker::DELETEALL),
    ];
    let defined: Vec<(String, String)> = def.constants.iter().map(|c| (c.name.clone(), c.value.clone())).collect();
    let ours: Vec<(String, String)> = mirrored.iter().map(|(n, v)| (n.to_string(), v.to_string())).collect();
    assert_eq!(ours, defined);
    assert!(def.constants.iter().all(|c| c.ty == "int32"), "{:?}", def.constants);
}

#[test]
fn every_custom_msg_file_has_a_mirror() {
    let defs =
        cds_reach::msgs::msg_def::parse_package_dir("cds_reach_msgs", &cds_reach::paths::repo_root().join("msgs"))
            .expect("msgs/ parses");
    let mirrored = [
        "DsState",
        "ObjectEstimate",
        "ObjectEstimates",
        "ObstacleTag",
        "ObstacleTags",
        "TaskSegment",
        "SimGroundTruth",
        "Perturbation",
    ];
    for d in &defs {
        assert!(mirrored.contains(&d.name.as_str()), "msgs/msg/{}.msg has no Rust mirror", d.name);
    }
    assert_eq!(defs.len(), mirrored.len());
}

#[test]
fn a_drifted_mirror_is_caught() {
    // A struct that claims to be geometry_msgs/Point but has its fields out of order.
    #[derive(Clone, serde::Serialize, serde::Deserialize)]
    struct Point {
        y: f64,
        x: f64,
        z: f64,
    }
    impl ros2_client::Message for Point {}
    impl RosMessage for Point {
        const PACKAGE: &'static str = "geometry_msgs";
        const NAME: &'static str = "Point";
    }
    let mut errors = Vec::new();
    check::<Point>(&mut errors);
    assert_eq!(errors.len(), 1, "{errors:?}");
}
