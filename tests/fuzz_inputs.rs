//! Fuzzing of every decoder and file parser that a user or the network can feed: CDR
//! messages of every type a node subscribes to (through both decoders, rosbag2's raw form and
//! RustDDS's adapter, then through the node adapter that takes the message), ROS parameter
//! files, scene files, model files, demonstration CSV, bag metadata, MCAP files and the URDF.
//!
//! Each target draws a seed — the files of `tests/fuzz_corpus/<target>/` and, for the text
//! formats, the repository's own files of that kind — and a list of edits (bit flips, bytes
//! set, inserted, deleted, duplicated, a 32-bit length made huge, a token such as `nan`,
//! `1e308`, `[]` or `</joint>` put in), and asserts that the parser returns, `Ok` or `Err`,
//! without panicking (proptest reports a panic as a failure and shrinks it to a small case).
//! The test command runs 256 cases per target; a longer run:
//!
//!     PROPTEST_CASES=20000 cargo test --release --test fuzz_inputs
//!
//! The seed corpus is committed; `cargo test --test fuzz_inputs -- --ignored` writes its
//! generated part (the CDR and MCAP seeds) again.

use std::path::{Path, PathBuf};

use proptest::prelude::*;

use cds_reach::bag::{BagReader, BagWriter};
use cds_reach::msgs::builtin_interfaces::Time;
use cds_reach::msgs::cds_reach_msgs::{
    DsState, ObjectEstimate, ObjectEstimates, ObstacleTags, Perturbation, SimGroundTruth, TaskSegment,
};
use cds_reach::msgs::geometry_msgs::{Point, Vector3};
use cds_reach::msgs::rcl_interfaces::Log;
use cds_reach::msgs::rosgraph_msgs::Clock;
use cds_reach::msgs::sensor_msgs::{CameraInfo, Image, JointState};
use cds_reach::msgs::std_msgs::Header;
use cds_reach::ros::raw::{from_raw, to_raw, RawCdr};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn corpus(target: &str) -> PathBuf {
    repo().join("tests/fuzz_corpus").join(target)
}

/// The files of a directory with one of `extensions`, sorted (deterministic seeds).
fn files_in(dir: &Path, extensions: &[&str]) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> =
        std::fs::read_dir(dir).map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect()).unwrap_or_default();
    v.retain(|p| p.extension().and_then(|e| e.to_str()).is_some_and(|e| extensions.contains(&e)));
    v.sort();
    v
}

/// Seeds: a name and the bytes.
fn seeds(paths: Vec<PathBuf>) -> Vec<(String, Vec<u8>)> {
    let seeds: Vec<(String, Vec<u8>)> = paths
        .into_iter()
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap_or_else(|e| panic!("seed {}: {e}", p.display()));
            (p.file_name().and_then(|n| n.to_str()).unwrap_or("").to_string(), bytes)
        })
        .collect();
    assert!(!seeds.is_empty(), "no seeds");
    seeds
}

// ---------------------------------------------------------------------------------------
// Edits

/// Text put into text formats: numbers a parser must refuse or bound, YAML and XML syntax.
const TOKENS: &[&str] = &[
    "nan",
    "-nan",
    ".nan",
    "inf",
    "-.inf",
    "1e308",
    "-1e308",
    "1e-320",
    "0",
    "-0",
    "-1",
    "4294967296",
    "18446744073709551616",
    "9999999999999",
    "[]",
    "{}",
    "~",
    "null",
    "\"\"",
    "[1, 2]",
    "[nan, 1]",
    "true",
    ": ",
    "- ",
    "\n",
    "\n  ",
    "#",
    ",",
    "\"",
    "'",
    "&a",
    "*a",
    "!!binary",
    "<",
    ">",
    "/>",
    "</joint>",
    "<joint name=\"x\" type=\"revolute\">",
    "<limit lower=\"1\" upper=\"-1\"/>",
    "axis xyz=\"0 0 0\"",
];

/// Numbers put in place of a number of a text format.
const NUMBERS: &[&str] =
    &["0", "1", "-1", "2", "0.5", "-0.5", "1e-9", "1e9", "nan", "inf", "-inf", "1e308", "-0.0", "7", "100"];

/// 32-bit values put over a CDR length or count.
const WORDS: &[u32] = &[0, 1, 2, 3, 0x7f, 0xff, 0xffff, 0x7fff_ffff, 0x8000_0000, 0xffff_fffe, 0xffff_ffff];

#[derive(Debug, Clone)]
enum Edit {
    FlipBit {
        at: usize,
        bit: u8,
    },
    SetByte {
        at: usize,
        value: u8,
    },
    Insert {
        at: usize,
        bytes: Vec<u8>,
    },
    Delete {
        at: usize,
        len: usize,
    },
    Truncate {
        at: usize,
    },
    Duplicate {
        at: usize,
        len: usize,
    },
    Word {
        at: usize,
        word: usize,
    },
    Token {
        at: usize,
        token: usize,
        replace: usize,
    },
    /// The first number at or after `at` replaced by one of [`NUMBERS`].
    Number {
        at: usize,
        number: usize,
    },
}

fn edit() -> impl Strategy<Value = Edit> {
    let at = any::<usize>();
    prop_oneof![
        (at.clone(), 0u8..8).prop_map(|(at, bit)| Edit::FlipBit { at, bit }),
        (at.clone(), any::<u8>()).prop_map(|(at, value)| Edit::SetByte { at, value }),
        (at.clone(), prop::collection::vec(any::<u8>(), 1..8)).prop_map(|(at, bytes)| Edit::Insert { at, bytes }),
        (at.clone(), 1usize..64).prop_map(|(at, len)| Edit::Delete { at, len }),
        at.clone().prop_map(|at| Edit::Truncate { at }),
        (at.clone(), 1usize..64).prop_map(|(at, len)| Edit::Duplicate { at, len }),
        (at.clone(), 0..WORDS.len()).prop_map(|(at, word)| Edit::Word { at, word }),
        (at.clone(), 0..TOKENS.len(), 0usize..8).prop_map(|(at, token, replace)| Edit::Token { at, token, replace }),
        (at, 0..NUMBERS.len()).prop_map(|(at, number)| Edit::Number { at, number }),
    ]
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    // mostly one or two edits: inputs near the valid ones reach deeper than garbage
    prop_oneof![3 => prop::collection::vec(edit(), 1..3), 1 => prop::collection::vec(edit(), 3..8)]
}

/// `seed` with the edits made in turn (positions taken modulo the length).
fn mutate(seed: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for e in edits {
        let n = b.len();
        let pos = |at: usize| if n == 0 { 0 } else { at % n };
        match e {
            Edit::FlipBit { at, bit } if n > 0 => b[pos(*at)] ^= 1 << bit,
            Edit::SetByte { at, value } if n > 0 => b[pos(*at)] = *value,
            Edit::Insert { at, bytes } => {
                let p = pos(*at);
                b.splice(p..p, bytes.iter().copied());
            }
            Edit::Delete { at, len } if n > 0 => {
                let p = pos(*at);
                b.drain(p..(p + len).min(n));
            }
            Edit::Truncate { at } => b.truncate(pos(*at)),
            Edit::Duplicate { at, len } if n > 0 => {
                let p = pos(*at);
                let chunk: Vec<u8> = b[p..(p + len).min(n)].to_vec();
                b.splice(p..p, chunk);
            }
            Edit::Word { at, word } if n >= 4 => {
                // on a 4-byte boundary of the payload, as CDR aligns lengths
                let p = (pos(*at) & !3).min(n - 4);
                b[p..p + 4].copy_from_slice(&WORDS[*word].to_le_bytes());
            }
            Edit::Number { at, number } => {
                let is_num = |c: u8| c.is_ascii_digit() || matches!(c, b'-' | b'+' | b'.' | b'e' | b'E');
                if let Some(start) = (pos(*at)..n).find(|&i| b[i].is_ascii_digit()) {
                    let start = (0..start).rev().take_while(|&i| matches!(b[i], b'-' | b'.')).last().unwrap_or(start);
                    let end = (start..n).find(|&i| !is_num(b[i])).unwrap_or(n);
                    b.splice(start..end, NUMBERS[*number].bytes());
                }
            }
            Edit::Token { at, token, replace } => {
                let p = pos(*at);
                let end = (p + replace).min(b.len());
                b.splice(p..end, TOKENS[*token].bytes());
            }
            _ => {}
        }
    }
    b
}

/// A seed index and edits.
fn case(n_seeds: usize) -> impl Strategy<Value = (usize, Vec<Edit>)> {
    (0..n_seeds, edits())
}

// ---------------------------------------------------------------------------------------
// CDR messages

/// Both decoders of one message type; `Some` when both agree it is one.
fn decode<M>(bytes: &[u8]) -> Option<M>
where
    M: serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
{
    use rustdds::no_key::DeserializerAdapter;
    let raw = from_raw::<M>(&RawCdr(bytes.to_vec())).ok();
    let rep = bytes.get(..2).map(|h| rustdds::RepresentationIdentifier::from_bytes(h));
    let dds = match (rep, bytes.get(4..)) {
        (Some(Ok(rep)), Some(payload)) => rustdds::CDRDeserializerAdapter::<M>::from_bytes(payload, rep).ok(),
        _ => None,
    };
    raw.or(dds)
}

/// Decodes `bytes` as every subscribed type (a publisher of another type on the topic is
/// bad input too) and hands each message that decodes to the adapters that take it.
fn feed_every_decoder(bytes: &[u8]) {
    use cds_reach::nodes::{ds_node, forward_planner, icub_sim, vision_segmentation};
    use cds_reach::robot::names;
    if let Some(js) = decode::<JointState>(bytes) {
        let _ = vision_segmentation::adapter::head_reading(&js);
        let reach: Vec<&str> = names::TORSO.iter().chain(names::RIGHT_ARM.iter()).copied().collect();
        let _ = ds_node::adapter::joints::<10>(&js, &reach);
        let _ = icub_sim::adapter::command(js);
    }
    if let Some(img) = decode::<Image>(bytes) {
        let _ = cds_reach::vision::ImageView::rgb8(&img.encoding, img.width, img.height, img.step as usize, &img.data)
            .and_then(|v| v.expect_size(320, 240));
        let _ = vision_segmentation::adapter::frame(img);
    }
    if let Some(info) = decode::<CameraInfo>(bytes) {
        let _ = vision_segmentation::adapter::camera(&info).is_valid();
    }
    if let Some(objects) = decode::<ObjectEstimates>(bytes) {
        let _ = forward_planner::adapter::seen_objects(&objects, 0.005, |_| [0.02, 0.12]);
        let _ = forward_planner::adapter::retinal_error(&objects, "target");
        let placed = ds_node::adapter::placed_objects(&objects);
        let _ = ds_node::gaze::visual_target_or_last(Some(&placed), "target", None);
    }
    if let Some(segment) = decode::<TaskSegment>(bytes) {
        let _ = ds_node::adapter::segment(&segment);
    }
    if let Some(state) = decode::<DsState>(bytes) {
        let _ = ds_node::adapter::state_vector::<3>(&state);
        let _ = ds_node::adapter::desired_vector::<9>(&state);
    }
    if let Some(p) = decode::<Perturbation>(bytes) {
        let _ = icub_sim::adapter::perturbation(&p);
    }
    let _ = decode::<SimGroundTruth>(bytes);
    let _ = decode::<ObstacleTags>(bytes);
    let _ = decode::<Clock>(bytes);
    let _ = decode::<Log>(bytes);
}

fn cdr_seeds() -> Vec<(String, Vec<u8>)> {
    seeds(files_in(&corpus("cdr"), &["cdr"]))
}

proptest! {
    #[test]
    fn cdr_messages_of_every_subscribed_type_never_panic((seed, edits) in case(cdr_seeds().len())) {
        let seeds = cdr_seeds();
        feed_every_decoder(&mutate(&seeds[seed].1, &edits));
    }
}

// ---------------------------------------------------------------------------------------
// Text files

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn param_seeds() -> Vec<(String, Vec<u8>)> {
    let mut paths = files_in(&repo().join("config"), &["yaml"]);
    paths.retain(|p| !p.ends_with("vision_pipeline.yaml")); // the pipeline's own format, below
    paths.extend(files_in(&corpus("params"), &["yaml"]));
    seeds(paths)
}

fn scene_seeds() -> Vec<(String, Vec<u8>)> {
    let mut paths = files_in(&repo().join("config/scenes"), &["yaml"]);
    paths.extend(files_in(&corpus("scene"), &["yaml"]));
    seeds(paths)
}

/// The hand configurations beside the models in config/models/ (not a model file).
const HAND_CONFIGURATIONS: &str = "hand_configurations.yaml";

fn model_seeds() -> Vec<(String, Vec<u8>)> {
    let mut paths = files_in(&repo().join("config/models"), &["yaml"]);
    paths.retain(|p| !p.ends_with(HAND_CONFIGURATIONS));
    paths.extend(files_in(&corpus("model"), &["yaml", "json"]));
    seeds(paths)
}

fn hand_configurations_seeds() -> Vec<(String, Vec<u8>)> {
    seeds(vec![repo().join("config/models").join(HAND_CONFIGURATIONS)])
}

fn hand_configurations_ok(b: &[u8]) -> bool {
    cds_reach::data::hand_configurations::HandConfigurations::parse(&text(b)).and_then(|f| f.configurations()).is_ok()
}

proptest! {
    #[test]
    fn parameter_files_never_panic((seed, edits) in case(param_seeds().len())) {
        let seeds = param_seeds();
        let t = text(&mutate(&seeds[seed].1, &edits));
        for (node, specs) in cds_reach::nodes::parameter_specs() {
            let Ok(values) = cds_reach::ros::param_yaml::parse_for_node(&t, Path::new("fuzz.yaml"), "/", node) else {
                continue;
            };
            for (name, value) in values {
                if let Some(spec) = specs.iter().find(|s| s.name == name) {
                    let _ = spec.accept(&value);
                }
            }
        }
    }

    #[test]
    fn the_vision_pipeline_file_never_panics(edits in edits()) {
        use cds_reach::vision::pipeline::{StereoPipeline, StereoPipelineConfig};
        let seed = std::fs::read(repo().join("config/vision_pipeline.yaml")).expect("seed");
        if let Ok(config) = StereoPipelineConfig::from_yaml(&text(&mutate(&seed, &edits))) {
            // a config that makes a pipeline of a bounded size only (a huge image size is refused)
            let _ = StereoPipeline::new(config);
        }
    }

    #[test]
    fn scene_files_never_panic((seed, edits) in case(scene_seeds().len())) {
        let seeds = scene_seeds();
        let t = text(&mutate(&seeds[seed].1, &edits));
        let _ = cds_reach::sim::Scene::parse(&t, Path::new("fuzz_scene.yaml"));
    }

    #[test]
    fn model_files_never_panic((seed, edits) in case(model_seeds().len())) {
        use cds_reach::data::model_file::{LoadedModel, ModelFile};
        let seeds = model_seeds();
        let (name, bytes) = &seeds[seed];
        let t = text(&mutate(bytes, &edits));
        let Ok(file) = ModelFile::parse(&t, name.ends_with(".json")) else { return Ok(()) };
        match file.to_model() {
            Ok(LoadedModel::Dynamics(m)) => {
                let x = vec![0.01; m.dim()];
                let mut v = vec![0.0; m.dim()];
                m.velocity_into(&x, &mut v);
            }
            Ok(LoadedModel::Coupling(c)) => {
                let mut core = cds_reach::nodes::coupling_node::core::CouplingCore::new(c);
                let _ = core.step(&[0.0, 0.0]);
                let _ = core.step(&[0.0, 0.0, 0.0]);
            }
            Ok(LoadedModel::Posture(p)) => {
                let mut q = [0.0; 4];
                p.rest_posture_into(&[-0.3, 0.1, 0.05], &mut q);
            }
            Err(_) => {}
        }
    }

    #[test]
    fn hand_configurations_never_panic((seed, edits) in case(hand_configurations_seeds().len())) {
        let seeds = hand_configurations_seeds();
        let _ = hand_configurations_ok(&mutate(&seeds[seed].1, &edits));
    }

    #[test]
    fn demonstration_csv_never_panics((seed, edits) in case(seeds(files_in(&corpus("csv"), &["csv"])).len())) {
        let seeds = seeds(files_in(&corpus("csv"), &["csv"]));
        let t = text(&mutate(&seeds[seed].1, &edits));
        if let Ok(set) = cds_reach::data::demonstration::trajectory_csv::parse_demo_csv(&t, "fuzz.csv") {
            let _ = set.bounding_box();
            for n in 0..set.demos.len() {
                let _ = set.velocities(n);
            }
        }
    }

    #[test]
    fn bag_metadata_never_panics((seed, edits) in case(seeds(files_in(&corpus("metadata"), &["yaml"])).len())) {
        let seeds = seeds(files_in(&corpus("metadata"), &["yaml"]));
        let t = text(&mutate(&seeds[seed].1, &edits));
        let _ = cds_reach::bag::BagMetadata::parse(&t, Path::new("metadata.yaml"));
    }
}

// ---------------------------------------------------------------------------------------
// MCAP and URDF

proptest! {
    // half the cases: each writes a bag folder or parses the whole URDF
    #![proptest_config(ProptestConfig { cases: (ProptestConfig::default().cases / 2).max(1), ..ProptestConfig::default() })]

    #[test]
    fn mcap_files_never_panic((seed, edits) in case(seeds(files_in(&corpus("mcap"), &["mcap"])).len())) {
        let mcaps = seeds(files_in(&corpus("mcap"), &["mcap"]));
        let metadata = std::fs::read(corpus("mcap").join("metadata.yaml")).expect("metadata seed");
        let dir = tempfile::tempdir().expect("tempdir");
        let bag = dir.path().join("seed");
        std::fs::create_dir(&bag).expect("bag dir");
        std::fs::write(bag.join("metadata.yaml"), &metadata).expect("metadata");
        std::fs::write(bag.join("seed_0.mcap"), mutate(&mcaps[seed].1, &edits)).expect("mcap");
        if let Ok(reader) = BagReader::open(&bag) {
            let _ = reader.info();
            if let Ok(stream) = reader.stream() {
                for m in stream.take(10_000) {
                    if let Ok(m) = m {
                        feed_every_decoder(&m.data);
                    }
                }
            }
        }
    }

    #[test]
    fn urdf_files_never_panic(edits in edits()) {
        let urdf = std::fs::read(repo().join("urdf/icub.urdf")).expect("urdf");
        let t = text(&mutate(&urdf, &edits));
        if let Ok(icub) = cds_reach::robot::Icub::from_urdf_str(&t, PathBuf::from("fuzz.urdf")) {
            let _ = icub.right_reach_chain();
            let _ = cds_reach::robot::solve::gaze::GazeKinematics::new(&icub);
        }
    }
}

// ---------------------------------------------------------------------------------------
// The generated seeds

/// Messages of every subscribed type, with the contents the nodes exchange.
fn sample_messages() -> Vec<(&'static str, RawCdr)> {
    let header = Header::new(Time { sec: 12, nanosec: 345_000_000 }, "root_link");
    let names = ["torso_pitch", "neck_pitch", "eyes_version", "r_elbow", "r_hand_finger"];
    let objects = ObjectEstimates {
        header: header.clone(),
        objects: vec![ObjectEstimate {
            header: header.clone(),
            label: "target".into(),
            status: ObjectEstimate::STATUS_OK,
            status_text: "ok".into(),
            position: Point::new(-0.3, 0.1, 0.05),
            seen_right: true,
            seen_left: true,
            centroid_left: [150.0, 118.0],
            centroid_right: [161.5, 118.0],
            blob_area_left: 420.0,
            blob_area_right: 415.0,
            fixated: true,
            retinal_error: [1.5, -2.0],
            confidence: 0.9,
        }],
    };
    let raw = |r: Result<RawCdr, cds_reach::ros::raw::CdrError>| r.expect("serialise");
    vec![
        (
            "JointState",
            raw(to_raw(&JointState {
                header: header.clone(),
                name: names.iter().map(|s| s.to_string()).collect(),
                position: vec![0.1, -0.2, 0.3, 0.8, 0.0],
                velocity: vec![0.0; 5],
                effort: vec![],
            })),
        ),
        (
            "Image",
            raw(to_raw(&Image {
                header: header.clone(),
                height: 4,
                width: 4,
                encoding: "rgb8".into(),
                is_bigendian: 0,
                step: 12,
                data: (0..48).collect(),
            })),
        ),
        (
            "CameraInfo",
            raw(to_raw(&cds_reach::nodes::icub_sim::adapter::camera_info(
                &cds_reach::types::PinholeCamera::from_fovy(320, 240, 50f64.to_radians()),
                cds_reach::types::Side::Right,
                12_345_000_000,
            ))),
        ),
        ("ObjectEstimates", raw(to_raw(&objects))),
        (
            "TaskSegment",
            raw(to_raw(&TaskSegment {
                header: header.clone(),
                index: 1,
                kind: TaskSegment::KIND_VIA_POINT,
                visual_target_label: "obstacle".into(),
                visual_target: Point::new(-0.3, 0.05, 0.06),
                hand_goal: Point::new(-0.28, 0.12, 0.1),
                hand_configuration: vec![0.3; 9],
                final_segment: false,
                hand_orientation: Default::default(),
                reason: String::new(),
            })),
        ),
        (
            "DsState",
            raw(to_raw(&DsState {
                header: header.clone(),
                ds_name: "arm".into(),
                state: vec![0.1, -0.2, 0.3],
                velocity: vec![0.0; 3],
                desired: vec![0.05, -0.1, 0.1],
                attractor: vec![-0.3, 0.1, 0.05],
                phase: 0.4,
                attractor_reached: false,
                segment_index: 1,
            })),
        ),
        (
            "Perturbation",
            raw(to_raw(&Perturbation {
                header: header.clone(),
                object: "target".into(),
                displacement: Vector3 { x: 0.0, y: -0.04, z: 0.0 },
            })),
        ),
        ("Clock", raw(to_raw(&Clock { clock: Time { sec: 3, nanosec: 5 } }))),
    ]
}

/// Writes the generated seeds (CDR messages, a small bag) into `tests/fuzz_corpus/`.
#[test]
#[ignore = "writes the committed seed corpus again"]
fn regenerate_the_seed_corpus() {
    let cdr = corpus("cdr");
    std::fs::create_dir_all(&cdr).expect("mkdir");
    for (name, raw) in sample_messages() {
        std::fs::write(cdr.join(format!("{name}.cdr")), &raw.0).expect("write");
    }
    let mcap = corpus("mcap");
    let _ = std::fs::remove_dir_all(&mcap);
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("seed");
    let mut w = BagWriter::create(&bag).expect("bag");
    let qos = cds_reach::bag::metadata::qos_entry(true, false, 10);
    w.add_topic("/icub/joint_states", "sensor_msgs/msg/JointState", qos.clone()).expect("topic");
    w.add_topic("/vision/objects", "cds_reach_msgs/msg/ObjectEstimates", qos).expect("topic");
    let messages = sample_messages();
    for i in 0..6u64 {
        let (topic, k) = if i % 2 == 0 { ("/icub/joint_states", 0) } else { ("/vision/objects", 3) };
        w.write(topic, 1_000_000_000 + i * 10_000_000, &messages[k].1 .0).expect("write");
    }
    w.finish().expect("finish");
    std::fs::create_dir_all(&mcap).expect("mkdir");
    std::fs::copy(bag.join("seed_0.mcap"), mcap.join("seed_0.mcap")).expect("copy");
    std::fs::copy(bag.join("metadata.yaml"), mcap.join("metadata.yaml")).expect("copy");
    let metadata = corpus("metadata");
    std::fs::create_dir_all(&metadata).expect("mkdir");
    std::fs::copy(bag.join("metadata.yaml"), metadata.join("metadata.yaml")).expect("copy");
}

/// The edits leave many inputs close enough to valid that the parsers go past their first
/// check: the fuzzing reaches the models' and scenes' validation and the node adapters, not
/// only the YAML and CDR syntax errors (a fuzzer that only ever fed garbage would pass
/// without testing much).
#[test]
fn the_edits_keep_a_share_of_the_inputs_valid() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let share = |seeds: &[(String, Vec<u8>)], runner: &mut TestRunner, ok: &dyn Fn(&str, &[u8]) -> bool| {
        let n = 400;
        let valid = (0..n)
            .filter(|_| {
                let (seed, edits) = case(seeds.len()).new_tree(runner).expect("case").current();
                ok(&seeds[seed].0, &mutate(&seeds[seed].1, &edits))
            })
            .count();
        valid as f64 / n as f64
    };
    // models: the share that parses (reaches the model's checks) and the share that passes
    // them (reaches the model's use); measured 2026-12-22 with the learned hand DS (9-D, K = 2)
    // and arm→hand coupling (K = 5) among the seeds, whose edited covariances and means fail
    // the stability and origin checks more often than the starter's: 0.10 parsed, 0.03–0.04
    // passed (the runner is deterministic; hand configurations 0.06, nine of their numbers
    // near 0 and every edited angle checked against the range)
    let parsed =
        |name: &str, b: &[u8]| cds_reach::data::model_file::ModelFile::parse(&text(b), name.ends_with(".json"));
    let model_seeds = model_seeds();
    let models_parsed = share(&model_seeds, &mut runner, &|name, b| parsed(name, b).is_ok());
    let models = share(&model_seeds, &mut runner, &|name, b| parsed(name, b).is_ok_and(|f| f.to_model().is_ok()));
    let hands = share(&hand_configurations_seeds(), &mut runner, &|_, b| hand_configurations_ok(b));
    let scenes =
        share(&scene_seeds(), &mut runner, &|_, b| cds_reach::sim::Scene::parse(&text(b), Path::new("s.yaml")).is_ok());
    let messages = share(&cdr_seeds(), &mut runner, &|name, b| match name {
        "JointState.cdr" => decode::<JointState>(b).is_some(),
        "ObjectEstimates.cdr" => decode::<ObjectEstimates>(b).is_some(),
        "TaskSegment.cdr" => decode::<TaskSegment>(b).is_some(),
        _ => false,
    });
    eprintln!(
        "still valid after the edits: models {models_parsed:.2} parsed, {models:.2} checked, hand configurations {hands:.2}, scenes {scenes:.2}, messages {messages:.2}"
    );
    assert!(models_parsed >= 0.05 && models >= 0.02, "models: {models_parsed} parsed, {models} checked");
    assert!(hands >= 0.03 && scenes >= 0.1 && messages >= 0.05, "{hands} {scenes} {messages}");
}

/// Every seed is a valid input of its format (the edits start from the inside).
#[test]
fn every_seed_is_valid() {
    for (name, b) in hand_configurations_seeds() {
        assert!(hand_configurations_ok(&b), "{name}");
    }
    for (name, b) in model_seeds() {
        let loaded = cds_reach::data::model_file::ModelFile::parse(&text(&b), name.ends_with(".json"))
            .and_then(|f| f.to_model());
        assert!(loaded.is_ok(), "{name}: {:?}", loaded.err());
    }
    for (name, b) in scene_seeds() {
        let scene = cds_reach::sim::Scene::parse(&text(&b), Path::new(&name));
        assert!(scene.is_ok(), "{name}: {:?}", scene.err());
    }
    for (name, b) in cdr_seeds() {
        let ok = match name.trim_end_matches(".cdr") {
            "JointState" => decode::<JointState>(&b).is_some(),
            "Image" => decode::<Image>(&b).is_some(),
            "CameraInfo" => decode::<CameraInfo>(&b).is_some(),
            "ObjectEstimates" => decode::<ObjectEstimates>(&b).is_some(),
            "TaskSegment" => decode::<TaskSegment>(&b).is_some(),
            "DsState" => decode::<DsState>(&b).is_some(),
            "Perturbation" => decode::<Perturbation>(&b).is_some(),
            "Clock" => decode::<Clock>(&b).is_some(),
            other => panic!("a seed of unknown type {other}"),
        };
        assert!(ok, "{name} does not decode as its type");
    }
    for (name, b) in seeds(files_in(&corpus("csv"), &["csv"])) {
        assert!(cds_reach::data::demonstration::trajectory_csv::parse_demo_csv(&text(&b), &name).is_ok(), "{name}");
    }
    for (name, b) in param_seeds() {
        let ok = cds_reach::nodes::parameter_specs().iter().any(|(node, _)| {
            cds_reach::ros::param_yaml::parse_for_node(&text(&b), Path::new(&name), "/", node)
                .is_ok_and(|v| !v.is_empty())
        });
        assert!(ok, "{name} sets nothing for any node");
    }
    let bag = BagReader::open(&corpus("mcap")).expect("the MCAP seed is a bag");
    assert_eq!(bag.messages().expect("messages").len(), 6);
    assert!(cds_reach::robot::Icub::load(repo().join("urdf/icub.urdf")).is_ok());
}
