//! Bags: recorded by `cds_reach bag record` from live nodes (ours and rclpy's), read
//! back by third-party readers (rosbags; mcap + mcap-ros2-support) with identical
//! messages; `cds_reach bag play` reaches an rclpy subscriber; bad bag folders give
//! clear errors and nothing is overwritten.

mod common;

use std::process::Command;
use std::time::{Duration, Instant};

use cds_reach::bag::{BagError, BagReader, BagWriter};
use cds_reach::msgs::builtin_interfaces::Time;
use cds_reach::msgs::cds_reach_msgs::DsState;
use cds_reach::msgs::sensor_msgs::{Image, JointState};
use cds_reach::msgs::std_msgs::Header;
use cds_reach::ros::raw::to_raw;
use cds_reach::ros::{NodeShell, QosPreset};
use common::Peer;

fn read_with_third_party(bag: &std::path::Path) -> serde_json::Value {
    let out = Command::new(common::venv_python())
        .arg(common::repo().join("tests/peers/read_bag.py"))
        .arg(bag)
        .output()
        .expect("run read_bag.py");
    assert!(out.status.success(), "read_bag.py failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("read_bag.py JSON")
}

fn ds(i: u32) -> DsState {
    DsState {
        header: Header::new(Time { sec: 100 + i as i32, nanosec: i * 1000 }, "root_link"),
        ds_name: "arm".into(),
        state: vec![0.1 * i as f64, -0.2, 0.3],
        velocity: vec![-0.01, 0.02 * i as f64, -0.03],
        desired: vec![],
        attractor: vec![-0.3, 0.2, 0.1],
        phase: i as f64 / 40.0,
        attractor_reached: i % 2 == 0,
        segment_index: i,
    }
}

fn image(i: u32) -> Image {
    Image {
        header: Header::new(Time { sec: 7, nanosec: i }, "r_eye_camera"),
        height: 240,
        width: 320,
        encoding: "rgb8".into(),
        is_bigendian: 0,
        step: 960,
        data: (0..320 * 240 * 3u32).map(|k| (k.wrapping_mul(31).wrapping_add(i * 7) % 251) as u8).collect(),
    }
}

/// `cds_reach bag record <what> -o <bag> --duration <seconds>` on `domain`, not started.
fn recorder(domain: u16, what: &[&str], bag: &std::path::Path, seconds: u32) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_cds_reach"));
    c.args(["bag", "record"])
        .args(what)
        .arg("-o")
        .arg(bag)
        .args(["--duration", &seconds.to_string()])
        .env("ROS_DOMAIN_ID", domain.to_string());
    c
}

/// [`recorder`], started.
fn start_recorder(domain: u16, what: &[&str], bag: &std::path::Path, seconds: u32) -> std::process::Child {
    recorder(domain, what, bag, seconds).spawn().expect("start recorder")
}

#[test]
fn recorded_bag_reads_back_identically_with_third_party_readers() {
    let domain = 31;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("live_bag");
    // zstd chunks (issue 29, item 8), as rosbag2's MCAP storage presets write them
    let mut recorder = recorder(domain, &["/bagtest/ds", "/bagtest/image", "/bagtest/joint_states"], &bag, 9)
        .args(["--compression", "zstd"])
        .spawn()
        .expect("start recorder");
    let talker = Peer::spawn(
        domain,
        &[
            "talk",
            "/bagtest/joint_states",
            "sensor_msgs/msg/JointState",
            "--rate",
            "50",
            "--duration",
            "3",
            "--warmup",
            "3",
        ],
    );
    let mut shell = NodeShell::start_on_domain(domain, "bag_source", vec![], Vec::<String>::new()).expect("node");
    let ds_pub = shell.publisher::<DsState>("/bagtest/ds", QosPreset::Command).expect("pub");
    let img_pub = shell.publisher::<Image>("/bagtest/image", QosPreset::SensorData).expect("pub");
    std::thread::sleep(Duration::from_secs(3));
    let start = Instant::now();
    for i in 0..40u32 {
        ds_pub.publish(ds(i)).expect("publish ds");
        if i % 4 == 0 {
            img_pub.publish(image(i / 4)).expect("publish image");
        }
        let next = Duration::from_millis(20 * (i as u64 + 1));
        if let Some(w) = next.checked_sub(start.elapsed()) {
            std::thread::sleep(w);
        }
    }
    let sent_js = talker.result(Duration::from_secs(30))["sent"].as_u64().expect("sent");
    let status = recorder.wait().expect("recorder exit");
    assert!(status.success(), "recorder failed");

    let ours = BagReader::open(&bag).expect("our reader opens it");
    let counts: std::collections::BTreeMap<_, _> = ours
        .metadata
        .topics_with_message_count
        .iter()
        .map(|t| (t.topic_metadata.name.clone(), t.message_count))
        .collect();
    assert_eq!(counts.get("/bagtest/ds"), Some(&40), "{counts:?}");
    assert_eq!(counts.get("/bagtest/image"), Some(&10), "{counts:?}");
    let mcap_file = std::fs::read(bag.join("live_bag_0.mcap")).expect("the mcap file");
    let summary = mcap::Summary::read(&mcap_file).expect("summary").expect("a summary");
    assert!(
        !summary.chunk_indexes.is_empty() && summary.chunk_indexes.iter().all(|c| c.compression == "zstd"),
        "chunks: {:?}",
        summary.chunk_indexes.iter().map(|c| c.compression.clone()).collect::<Vec<_>>()
    );

    let third = read_with_third_party(&bag);
    for reader in ["rosbags", "mcap_ros2"] {
        let msgs = third[reader].as_array().expect("messages");
        let on = |topic: &str| -> Vec<&serde_json::Value> {
            msgs.iter().filter(|m| m["topic"] == topic).map(|m| &m["value"]).collect()
        };
        let got_ds = on("/bagtest/ds");
        let want_ds: Vec<serde_json::Value> = (0..40).map(|i| serde_json::to_value(ds(i)).expect("json")).collect();
        assert_eq!(got_ds.len(), 40, "{reader}");
        for (g, w) in got_ds.iter().zip(&want_ds) {
            assert_eq!(*g, w, "{reader}: DsState differs");
        }
        let got_img = on("/bagtest/image");
        assert_eq!(got_img.len(), 10, "{reader}");
        for (i, g) in got_img.iter().enumerate() {
            assert_eq!(**g, serde_json::to_value(image(i as u32)).expect("json"), "{reader}: image {i} differs");
        }
        let got_js = on("/bagtest/joint_states");
        assert!(got_js.len() as f64 >= 0.9 * sent_js as f64, "{reader}: {} of {sent_js} joint states", got_js.len());
        assert!(got_js.iter().all(|m| m["name"].as_array().map(|a| a.len()) == Some(41)), "{reader}");
    }
}

/// A topic that streams faster than every 10 ms must not keep the recorder from finding a topic
/// that appears later (the closed-loop bags: /clock and joint states at 100 Hz each, the
/// ground truth joining a moment after).
#[test]
fn a_busy_topic_does_not_hide_a_later_one_from_the_recorder() {
    let domain = 33;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("busy_bag");
    let mut recorder = start_recorder(domain, &["--regex", "^/busytest/"], &bag, 7);
    let mut shell = NodeShell::start_on_domain(domain, "busy_source", vec![], Vec::<String>::new()).expect("node");
    let busy = shell.publisher::<DsState>("/busytest/busy", QosPreset::Command).expect("pub");
    let start = Instant::now();
    let mut late = None;
    let mut late_sent = 0u32;
    let mut i = 0u32;
    while start.elapsed() < Duration::from_secs(5) {
        busy.publish(ds(i)).expect("publish busy");
        if start.elapsed() > Duration::from_secs(2) {
            let late = match &late {
                Some(p) => p,
                None => late.insert(shell.publisher::<DsState>("/busytest/late", QosPreset::Command).expect("pub")),
            };
            if i % 10 == 0 {
                late.publish(ds(i)).expect("publish late");
                late_sent += 1;
            }
        }
        i += 1;
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(recorder.wait().expect("recorder exit").success(), "recorder failed");
    let ours = BagReader::open(&bag).expect("bag");
    let count = |name: &str| {
        ours.metadata.topics_with_message_count.iter().find(|t| t.topic_metadata.name == name).map(|t| t.message_count)
    };
    assert!(count("/busytest/busy").is_some_and(|n| n > 500), "busy: {:?}", count("/busytest/busy"));
    // discovery takes a moment: most of the late topic, not all of it
    let late = count("/busytest/late").expect("the late topic is in the bag");
    assert!(late as f64 >= 0.5 * late_sent as f64, "{late} of {late_sent} late messages");
}

/// A latched topic (reliable, transient local: `/planner/segment`, camera info) published once
/// before the recorder starts is in the bag: the recorder adapts its reader to the publishers'
/// offer as `ros2 bag record` does, from our nodes and from rclpy alike, and says so in the
/// metadata.
#[test]
fn a_latched_sample_published_before_the_recorder_started_is_recorded() {
    let domain = 34;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("latched_bag");
    // rclpy: one latched joint state (rate 0.1 Hz: the first message at once, the next after the run)
    let talker = Peer::spawn(
        domain,
        &["talk", "/latchtest/rclpy", "sensor_msgs/msg/JointState", "--qos", "latched", "--rate", "0.1"]
            .into_iter()
            .chain(["--duration", "9", "--warmup", "0"])
            .collect::<Vec<_>>(),
    );
    talker.wait_ready(Duration::from_secs(30));
    let mut shell = NodeShell::start_on_domain(domain, "latch_source", vec![], Vec::<String>::new()).expect("node");
    let latched = shell.publisher::<DsState>("/latchtest/ours", QosPreset::LatchedState).expect("pub");
    let volatile = shell.publisher::<DsState>("/latchtest/volatile", QosPreset::Command).expect("pub");
    latched.publish(ds(7)).expect("publish latched");
    volatile.publish(ds(8)).expect("publish volatile");
    std::thread::sleep(Duration::from_secs(2));
    let mut recorder = start_recorder(domain, &["--regex", "^/latchtest/"], &bag, 5);
    assert!(recorder.wait().expect("recorder exit").success(), "recorder failed");
    drop(talker);

    let ours = BagReader::open(&bag).expect("bag");
    let topic = |name: &str| ours.metadata.topics_with_message_count.iter().find(|t| t.topic_metadata.name == name);
    for name in ["/latchtest/ours", "/latchtest/rclpy"] {
        let t = topic(name).unwrap_or_else(|| panic!("{name} is in the bag: {:?}", ours.metadata));
        assert_eq!(t.message_count, 1, "{name}");
        let qos = &t.topic_metadata.offered_qos_profiles[0];
        assert_eq!(
            (qos["reliability"].as_str(), qos["durability"].as_str()),
            (Some("reliable"), Some("transient_local"))
        );
    }
    // a volatile sample sent before the recorder matched is gone, as with rosbag2
    assert!(topic("/latchtest/volatile").is_none_or(|t| t.message_count == 0));
    let third = read_with_third_party(&bag);
    let got: Vec<&serde_json::Value> =
        third["rosbags"].as_array().expect("messages").iter().filter(|m| m["topic"] == "/latchtest/ours").collect();
    assert_eq!(got.len(), 1);
    assert_eq!(got[0]["value"], serde_json::to_value(ds(7)).expect("json"));
}

#[test]
fn play_reaches_an_rclpy_subscriber() {
    let domain = 32;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("play_bag");
    let mut w = BagWriter::create(&bag).expect("create");
    w.add_topic(
        "/playtest/joint_states",
        "sensor_msgs/msg/JointState",
        cds_reach::bag::metadata::qos_entry(true, false, 10),
    )
    .expect("topic");
    let t0 = 1_000_000_000_000u64;
    for i in 0..30u64 {
        let js = JointState {
            header: Header::new(Time::now(), i.to_string()),
            name: vec!["r_elbow".into()],
            position: vec![i as f64 * 0.01],
            ..Default::default()
        };
        w.write("/playtest/joint_states", t0 + i * 20_000_000, &to_raw(&js).expect("raw").0).expect("write");
    }
    w.finish().expect("finish");

    let listener = Peer::spawn(
        domain,
        &["listen", "/playtest/joint_states", "sensor_msgs/msg/JointState", "--duration", "8", "--qos", "reliable"],
    );
    listener.wait_ready(Duration::from_secs(30));
    let started = Instant::now();
    let status = Command::new(env!("CARGO_BIN_EXE_cds_reach"))
        .args(["bag", "play"])
        .arg(&bag)
        .args(["--clock", "50", "--wait", "2"])
        .env("ROS_DOMAIN_ID", domain.to_string())
        .status()
        .expect("play");
    assert!(status.success());
    // 30 messages 20 ms apart take 0.58 s of bag time (plus the discovery wait).
    assert!(started.elapsed() >= Duration::from_millis(2500), "played faster than recorded");
    let r = listener.result(Duration::from_secs(30));
    let seqs: Vec<u64> = r["seqs"].as_array().expect("seqs").iter().filter_map(|v| v.as_u64()).collect();
    assert_eq!(seqs, (0..30).collect::<Vec<_>>(), "{r}");
}

#[test]
fn bad_bag_folders_are_refused_clearly() {
    let dir = tempfile::tempdir().expect("tempdir");
    // Missing.
    let e = BagReader::open(&dir.path().join("nope")).err().expect("missing is an error");
    assert!(matches!(e, BagError::Missing(_)), "{e}");
    // Not a bag.
    let not_bag = dir.path().join("not_bag");
    std::fs::create_dir(&not_bag).expect("mkdir");
    std::fs::write(not_bag.join("readme.txt"), "hello").expect("write");
    let e = BagReader::open(&not_bag).err().expect("not a bag");
    assert!(matches!(e, BagError::NotRosbag2 { .. }), "{e}");
    std::fs::write(not_bag.join("metadata.yaml"), "just: [text").expect("write");
    assert!(matches!(BagReader::open(&not_bag).err(), Some(BagError::NotRosbag2 { .. })));

    // Truncated: a good bag whose MCAP file lost its second half.
    let bag = dir.path().join("good");
    let mut w = BagWriter::create(&bag).expect("create");
    w.add_topic("/t", "sensor_msgs/msg/JointState", cds_reach::bag::metadata::qos_entry(true, false, 10))
        .expect("topic");
    for i in 0..200u64 {
        let js = JointState { name: vec!["a".into()], position: vec![i as f64], ..Default::default() };
        w.write("/t", i, &to_raw(&js).expect("raw").0).expect("write");
    }
    w.finish().expect("finish");
    assert_eq!(BagReader::open(&bag).expect("opens").messages().expect("reads").len(), 200);
    let mcap = bag.join("good_0.mcap");
    let bytes = std::fs::read(&mcap).expect("read");
    std::fs::write(&mcap, &bytes[..bytes.len() / 2]).expect("truncate");
    let e = BagReader::open(&bag).err().expect("truncated is an error");
    assert!(matches!(e, BagError::Damaged { .. }), "{e}");
    assert!(e.to_string().contains("good_0.mcap"), "{e}");

    // Recording into an existing folder is refused and leaves it alone.
    let e = BagWriter::create(&not_bag).err().expect("exists");
    assert!(matches!(e, BagError::Exists(_)), "{e}");
    assert_eq!(std::fs::read_to_string(not_bag.join("readme.txt")).expect("still there"), "hello");
}

/// A topic whose message definition cannot be found (a type no package here defines) is
/// skipped and named, in the log and in the bag's metadata, and the other topics are recorded
/// into a complete bag (before: the whole recording stopped, and no metadata.yaml was left).
/// A bag of `count` camera images written by our writer (4 MiB chunks: ~18 images a chunk).
fn write_image_bag(folder: &std::path::Path, count: u32) -> Vec<Vec<u8>> {
    let mut w = BagWriter::create(folder).expect("create");
    w.add_topic("/cam", "sensor_msgs/msg/Image", cds_reach::bag::metadata::qos_entry(false, false, 10)).expect("topic");
    let data: Vec<Vec<u8>> = (0..count).map(|i| to_raw(&image(i)).expect("raw").0).collect();
    for (i, d) in data.iter().enumerate() {
        w.write("/cam", 1_000_000_000 + i as u64 * 33_000_000, d).expect("write");
    }
    w.finish().expect("finish");
    data
}

/// A recording cut off (the recorder killed, the disk full) leaves no metadata.yaml, and its
/// MCAP file without the summary: the bag is read as `ros2 bag reindex` rebuilds it, up to
/// where it was cut off, and says so (issue 28; before, "cannot read metadata.yaml").
#[test]
fn a_bag_without_metadata_is_rebuilt_from_its_mcap_file_up_to_where_it_was_cut_off() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("cut");
    let written = write_image_bag(&bag, 60);
    std::fs::remove_file(bag.join("metadata.yaml")).expect("no metadata");
    // the file whole: every message, the metadata counted from them
    let reader = BagReader::open(&bag).expect("rebuilt");
    let why = reader.rebuilt.clone().expect("says it was rebuilt");
    assert!(!why.contains("cut off"), "{why}");
    assert_eq!(reader.metadata.message_count, 60);
    assert_eq!(reader.metadata.topics_with_message_count[0].topic_metadata.type_name, "sensor_msgs/msg/Image");
    assert_eq!(reader.metadata.duration.nanoseconds, 59 * 33_000_000);
    let all: Vec<Vec<u8>> = reader.messages().expect("reads").into_iter().map(|m| m.data).collect();
    assert_eq!(all, written);
    assert!(reader.info().contains("rebuilt"), "{}", reader.info());
    // cut off in its third chunk: the two whole chunks' messages, in order, and the cut named
    let mcap = bag.join("cut_0.mcap");
    let bytes = std::fs::read(&mcap).expect("read");
    std::fs::write(&mcap, &bytes[..bytes.len() * 3 / 4]).expect("truncate");
    let reader = BagReader::open(&bag).expect("rebuilt");
    assert!(reader.rebuilt.as_deref().is_some_and(|w| w.contains("cut_0.mcap cut off")), "{:?}", reader.rebuilt);
    let kept: Vec<Vec<u8>> = reader.messages().expect("reads").into_iter().map(|m| m.data).collect();
    let n = kept.len();
    assert!((18..60).contains(&n), "{n} of 60 messages kept");
    assert_eq!(kept[..], written[..n], "the messages before the cut, unchanged");
    assert_eq!(reader.metadata.message_count, n as u64);
    // a folder with neither: still not a bag
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).expect("mkdir");
    assert!(matches!(BagReader::open(&empty).err(), Some(BagError::NotRosbag2 { .. })));
}

/// `bag record` killed (SIGKILL) mid-recording: what it had written is still a bag our
/// reader opens, every message whole.
#[test]
fn a_recorder_killed_mid_recording_leaves_a_bag_that_is_read_up_to_the_kill() {
    let domain = 43;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("killed");
    let mut shell = NodeShell::start_on_domain(domain, "killed_source", vec![], Vec::<String>::new()).expect("node");
    let cam = shell.publisher::<Image>("/killtest/cam", QosPreset::Command).expect("pub");
    let mut rec = start_recorder(domain, &["--regex", "^/killtest/"], &bag, 60);
    // 30 images a second (230 kB each, 4 MiB chunks: a chunk every ~0.6 s) until two chunks
    // are on disk, then the kill
    let start = Instant::now();
    let mcap = bag.join("killed_0.mcap");
    let mut i = 0;
    while std::fs::metadata(&mcap).map_or(0, |m| m.len()) < 9 * 1024 * 1024 {
        assert!(start.elapsed() < Duration::from_secs(40), "the recorder wrote {i} images' worth too slowly");
        cam.publish(image(i)).expect("publish");
        i += 1;
        std::thread::sleep(Duration::from_millis(33));
    }
    rec.kill().expect("SIGKILL");
    let _ = rec.wait();
    assert!(!bag.join("metadata.yaml").exists(), "killed: no metadata.yaml");
    let reader = BagReader::open(&bag).expect("the killed recording opens");
    assert!(reader.rebuilt.as_deref().is_some_and(|w| w.contains("cut off")), "{:?}", reader.rebuilt);
    let messages = reader.messages().expect("reads");
    assert!(messages.len() >= 2 * 17, "{} images kept of {i} published", messages.len());
    for m in &messages {
        let img: Image = m.decode().expect("a whole image");
        assert_eq!((img.width, img.height, img.data.len()), (320, 240, 320 * 240 * 3));
    }
    drop(shell);
}

#[test]
fn a_topic_of_an_unknown_type_is_skipped_and_named_and_the_rest_is_recorded() {
    use cds_reach::ros::raw::{RawCdr, RawCdrAdapter};
    let domain = 35;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("unknown_type_bag");
    let context = cds_reach::ros::domain::context_on(domain).expect("context");
    let participant = context.domain_participant();
    let qos = rustdds::QosPolicyBuilder::new().build();
    let topic = participant
        .create_topic(
            "rt/unknowntest/bogus".into(),
            "bogus_msgs::msg::dds_::Nothing_".into(),
            &qos,
            rustdds::TopicKind::NoKey,
        )
        .expect("topic");
    let bogus = participant
        .create_publisher(&qos)
        .expect("publisher")
        .create_datawriter_no_key::<RawCdr, RawCdrAdapter>(&topic, None)
        .expect("writer");
    let mut shell = NodeShell::start_on_domain(domain, "unknown_source", vec![], Vec::<String>::new()).expect("node");
    let known = shell.publisher::<DsState>("/unknowntest/known", QosPreset::Command).expect("pub");
    let recorder = Command::new(env!("CARGO_BIN_EXE_cds_reach"))
        .args(["bag", "record", "--regex", "^/unknowntest/", "-o"])
        .arg(&bag)
        .args(["--duration", "4"])
        .env("ROS_DOMAIN_ID", domain.to_string())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start recorder");
    let start = Instant::now();
    let mut i = 0;
    while start.elapsed() < Duration::from_secs(4) {
        let _ = bogus.write(RawCdr(vec![0, 1, 0, 0, 1, 2, 3, 4]), None);
        known.publish(ds(i)).expect("publish");
        i += 1;
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = recorder.wait_with_output().expect("recorder exit");
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "the recording went on: {log}");
    assert!(log.contains("not recording /unknowntest/bogus"), "named in the log: {log}");
    let ours = BagReader::open(&bag).expect("a complete bag");
    let names: Vec<&str> =
        ours.metadata.topics_with_message_count.iter().map(|t| t.topic_metadata.name.as_str()).collect();
    assert_eq!(names, ["/unknowntest/known"]);
    let skipped = ours.metadata.custom_data.as_ref().and_then(|c| c.get("cds_reach.skipped:/unknowntest/bogus"));
    assert!(
        skipped.is_some_and(|why| why.contains("bogus_msgs")),
        "named in the metadata: {:?}",
        ours.metadata.custom_data
    );
    let third = read_with_third_party(&bag);
    let got = third["rosbags"].as_array().expect("messages").len();
    assert!(got > 50, "{got} messages read back by rosbags");
}

/// Writes `count` JointStates on `topic` at `t0_ns + i * step_ns` into a new bag `folder`.
fn write_joint_bag(folder: &std::path::Path, topic: &str, t0_ns: u64, step_ns: u64, count: u64) {
    let mut w = BagWriter::create(folder).expect("create");
    w.add_topic(topic, "sensor_msgs/msg/JointState", cds_reach::bag::metadata::qos_entry(true, false, 10))
        .expect("topic");
    for i in 0..count {
        let t = t0_ns + i * step_ns;
        let js = JointState { name: vec![topic.into()], position: vec![t as f64], ..Default::default() };
        w.write(topic, t, &to_raw(&js).expect("raw").0).expect("write");
    }
    w.finish().expect("finish");
}

/// A split bag (two storage files in `relative_file_paths`, as `ros2 bag record
/// --max-bag-size` leaves it) is read whole, its files' messages merged in log-time order,
/// the messages rosbags reads (before: only the first file was read).
#[test]
fn a_split_bag_is_read_from_all_its_files_in_log_time_order() {
    let dir = tempfile::tempdir().expect("tempdir");
    let split = dir.path().join("split");
    let second = dir.path().join("second");
    // Interleaved in time: file 0 holds even milliseconds on /a, file 1 odd ones on /b.
    write_joint_bag(&split, "/a", 1_000_000_000, 2_000_000, 60);
    write_joint_bag(&second, "/b", 1_001_000_000, 2_000_000, 50);
    std::fs::rename(second.join("second_0.mcap"), split.join("split_1.mcap")).expect("move the second file");
    let mut meta = cds_reach::bag::metadata::BagMetadata::load(&split).expect("metadata");
    let other = cds_reach::bag::metadata::BagMetadata::load(&second).expect("metadata");
    meta.relative_file_paths.push("split_1.mcap".into());
    let mut file_1 = other.files[0].clone();
    file_1.path = "split_1.mcap".into();
    meta.files.push(file_1);
    meta.message_count += other.message_count;
    meta.topics_with_message_count.extend(other.topics_with_message_count.clone());
    meta.duration.nanoseconds = 118_000_000;
    std::fs::write(split.join("metadata.yaml"), meta.to_yaml()).expect("metadata.yaml");

    let ours: Vec<(String, u64)> = BagReader::open(&split)
        .expect("opens")
        .messages()
        .expect("reads")
        .into_iter()
        .map(|m| (m.topic, m.log_time_ns))
        .collect();
    assert_eq!(ours.len(), 110, "both files' messages");
    assert!(ours.windows(2).all(|w| w[0].1 < w[1].1), "log-time order across files: {:?}", &ours[..6]);
    assert_eq!(ours.iter().filter(|(t, _)| t == "/b").count(), 50);
    let mut theirs: Vec<(String, u64)> = read_with_third_party(&split)["rosbags"]
        .as_array()
        .expect("rosbags list")
        .iter()
        .map(|m| (m["topic"].as_str().expect("topic").to_string(), m["log_time"].as_u64().expect("time")))
        .collect();
    // rosbags reads a split bag file after file; sorted, it is our sequence.
    theirs.sort_by_key(|&(_, t)| t);
    assert_eq!(ours, theirs, "the messages rosbags reads, in log-time order");
    let info = Command::new(env!("CARGO_BIN_EXE_cds_reach")).args(["bag", "info"]).arg(&split).output().expect("info");
    let text = String::from_utf8_lossy(&info.stdout);
    assert!(text.contains("split_0.mcap, split_1.mcap") && text.contains("Messages:          110"), "{text}");
}

/// Runs `cds_reach <args>` on `domain` and returns its peak resident memory in bytes, whether
/// it succeeded, and its stdout; `None` if it did not end within `timeout` (it is killed).
///
/// The command is started by a small Python process that reports `RUSAGE_CHILDREN`: a
/// process forked from this test process would count the test process's own high-water
/// mark at the fork in its `ru_maxrss` (Linux carries it across fork and exec), and other
/// tests running beside this one make that large.
fn peak_memory_of(args: &[&str], domain: u16, timeout: Duration) -> Option<(u64, bool, String)> {
    const REPORT: &str = "import resource, subprocess, sys\n\
        r = subprocess.run(sys.argv[2:])\n\
        open(sys.argv[1], 'w').write(str(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss))\n\
        sys.exit(r.returncode)\n";
    let report = tempfile::NamedTempFile::new().expect("report file");
    let mut child = Command::new(common::venv_python())
        .args(["-c", REPORT])
        .arg(report.path())
        .arg(env!("CARGO_BIN_EXE_cds_reach"))
        .args(args)
        .env("ROS_DOMAIN_ID", domain.to_string())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("start the command");
    let mut stdout = child.stdout.take().expect("stdout");
    let reader = std::thread::spawn(move || {
        let mut out = String::new();
        let _ = std::io::Read::read_to_string(&mut stdout, &mut out);
        out
    });
    let Some(status) = common::wait_for_exit(&mut child, timeout) else {
        let _ = child.kill();
        return None;
    };
    let out = reader.join().unwrap_or_default();
    let kb: u64 = std::fs::read_to_string(report.path()).ok()?.trim().parse().ok()?;
    Some((kb * 1024, status.success(), out))
}

/// `bag info` and `bag play` stream: on a 320 MB bag of camera images (a minute of one
/// 320×240 camera at 30 Hz is 415 MB) neither holds more than 96 MB (before: the whole file
/// was read into memory, and play copied every message once more).
#[test]
fn info_and_play_stream_a_large_bag_in_bounded_memory() {
    let domain = 36;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("camera");
    let mut w = BagWriter::create(&bag).expect("create");
    w.add_topic("/cam/image_raw", "sensor_msgs/msg/Image", cds_reach::bag::metadata::qos_entry(false, false, 5))
        .expect("topic");
    let frames = 1390u32; // × 230 415 B = 320 MB
    for i in 0..frames {
        let raw = to_raw(&image(i)).expect("raw");
        w.write("/cam/image_raw", 1_000_000_000 + i as u64 * 1_000_000, &raw.0).expect("write");
    }
    w.finish().expect("finish");
    let size: u64 =
        std::fs::read_dir(&bag).expect("ls").map(|e| e.expect("entry").metadata().expect("stat").len()).sum();
    assert!(size > 320_000_000, "the bag is {size} B");
    let limit = 96 * 1024 * 1024;

    let bag_arg = bag.to_str().expect("utf-8 path");
    let (peak, ok, _) = peak_memory_of(&["bag", "info", bag_arg], domain, Duration::from_secs(30)).expect("info ends");
    assert!(ok, "bag info failed");
    assert!(peak < limit, "bag info peaked at {} MB", peak >> 20);
    eprintln!("bag info on {} MB: peak {} MB", size >> 20, peak >> 20);

    let play = ["bag", "play", bag_arg, "--rate", "50", "--wait", "0", "--best-effort"];
    let (peak, ok, out) = peak_memory_of(&play, domain, Duration::from_secs(120)).expect("play ends");
    assert!(ok, "{out}");
    assert!(out.contains(&format!("published {frames} messages")), "{out}");
    assert!(peak < limit, "bag play peaked at {} MB", peak >> 20);
    eprintln!("bag play of {} MB: peak {} MB", size >> 20, peak >> 20);
}

/// `bag play` stops promptly on SIGINT while it waits for a message far ahead (before: it
/// slept until that message was due, here a minute).
#[test]
fn play_stops_promptly_on_sigint_between_sparse_messages() {
    let domain = 37;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("sparse");
    write_joint_bag(&bag, "/sparse", 1_000_000_000, 60_000_000_000, 2);
    let mut play = Command::new(env!("CARGO_BIN_EXE_cds_reach"))
        .args(["bag", "play"])
        .arg(&bag)
        .args(["--wait", "0", "--clock", "10"])
        .env("ROS_DOMAIN_ID", domain.to_string())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("play");
    std::thread::sleep(Duration::from_secs(2));
    assert!(play.try_wait().expect("poll").is_none(), "play waits for the second message");
    let sent = Instant::now();
    common::interrupt(&play);
    let stopped = common::wait_for_exit(&mut play, Duration::from_secs(5));
    let waited = sent.elapsed();
    let status = stopped.expect("play ended after SIGINT");
    assert!(waited < Duration::from_secs(1), "play took {waited:?} to stop");
    let mut out = String::new();
    std::io::Read::read_to_string(&mut play.stdout.take().expect("stdout"), &mut out).expect("stdout");
    assert!(status.success(), "{out}");
    assert!(out.contains("published 1 messages"), "{out}");
}

/// Issue 12, item 2: the simulator's `image_raw/compressed` recorded by `bag record` reads
/// back with rosbags and mcap-ros2 as PNG frames of the camera, and `bag play` delivers
/// them to an rclpy subscriber with Fast DDS's default settings, which decodes each with
/// OpenCV.
#[test]
fn compressed_images_of_the_simulator_are_recorded_read_by_third_parties_and_played_to_rclpy() {
    let domain = 38;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("compressed_bag");
    let topic = "/icub/cam/left/image_raw/compressed";
    let mut recorder = start_recorder(domain, &[topic], &bag, 8);
    let _sim =
        common::NodeProcess::spawn(env!("CARGO_BIN_EXE_icub_sim"), &["--ros-args", "-p", "max_duration:=30.0"], domain);
    assert!(recorder.wait().expect("recorder").success());
    let read = read_with_third_party(&bag);
    for reader in ["rosbags", "mcap_ros2"] {
        let frames: Vec<&serde_json::Value> =
            read[reader].as_array().expect(reader).iter().filter(|m| m["topic"] == topic).collect();
        assert!(frames.len() > 30, "{reader}: {} frames", frames.len());
        for f in &frames {
            assert_eq!(f["type"], "sensor_msgs/msg/CompressedImage", "{reader}");
            let v = &f["value"];
            let msg = cds_reach::msgs::sensor_msgs::CompressedImage {
                format: v["format"].as_str().expect("format").into(),
                data: v["data"].as_array().expect("data").iter().filter_map(|b| b.as_u64()).map(|b| b as u8).collect(),
                ..Default::default()
            };
            let image =
                cds_reach::ros::compressed_image::decompress_png(&msg, Default::default()).expect("a PNG frame");
            assert_eq!((image.width, image.height, image.encoding.as_str()), (320, 240, "rgb8"), "{reader}");
        }
    }
    let recorded = read["rosbags"].as_array().expect("rosbags").iter().filter(|m| m["topic"] == topic).count();

    let listener = Peer::spawn(
        domain + 1,
        // rclpy's default profile (reliable, depth 10) against `bag play --reliable` (the topic
        // was recorded best effort): a best-effort reader (depth 5) lost 4 of 235 frames while
        // CI loaded both cores
        &["listen", topic, "sensor_msgs/msg/CompressedImage", "--duration", "14", "--qos", "reliable", "--decode"],
    );
    listener.wait_ready(Duration::from_secs(30));
    let status = Command::new(env!("CARGO_BIN_EXE_cds_reach"))
        .args(["bag", "play"])
        .arg(&bag)
        .args(["--wait", "2", "--reliable"])
        .env("ROS_DOMAIN_ID", (domain + 1).to_string())
        .status()
        .expect("play");
    assert!(status.success());
    let r = listener.result(Duration::from_secs(30));
    let decoded = r["shapes"]["240x320x3"].as_u64().unwrap_or(0) as usize;
    assert_eq!(r["decode_failures"], 0, "{r}");
    assert!(decoded as f64 >= 0.99 * recorded as f64, "played {recorded}, rclpy decoded {decoded}");
}

/// Issue 12, item 1: with `ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`, `bag record` reads a
/// reliable rclpy camera on this host reliable (rosbag2's rule) and records every image,
/// past the 128th (with RustDDS's own announcement, its reliable reader takes 128
/// fragmented images from Fast DDS and then nothing:
/// docs/upstream/rustdds_reliable_fragment_reassembly.md). Read back by rosbags.
#[test]
fn a_reliable_rclpy_camera_is_recorded_whole() {
    let domain = 39;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("reliable_camera");
    let talker = Peer::reliable_image_talker(domain, "/bagrel/image_raw", 5);
    talker.wait_ready(Duration::from_secs(30));
    // the recorder finds the topic and subscribes during the talker's 5 s warm-up
    let mut recorder = recorder(domain, &["/bagrel/image_raw"], &bag, 16)
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        .spawn()
        .expect("start recorder");
    let sent = talker.result(Duration::from_secs(40))["sent"].as_u64().unwrap_or(0);
    assert!(common::wait_for_exit(&mut recorder, Duration::from_secs(30)).is_some_and(|s| s.success()), "recorder");
    assert!(sent > 200, "the talker sent {sent} images");
    let out = Command::new(common::venv_python())
        .arg(common::repo().join("tests/peers/read_bag.py"))
        .arg(&bag)
        .arg("--counts")
        .output()
        .expect("read_bag.py");
    assert!(out.status.success(), "read_bag.py: {}", String::from_utf8_lossy(&out.stderr));
    let counts: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let recorded = counts["rosbags_counts"]["/bagrel/image_raw"].as_u64().unwrap_or(0);
    assert_eq!(recorded, sent, "recorded {recorded} of {sent} reliable images");
}

/// rosbag2's player habits (issue 29, item 8): a zstd-compressed bag (`bag record
/// --compression zstd` writes such chunks) that rosbags and the mcap tools read; `bag play`
/// offers each topic with the QoS it was recorded with — the latched `/planner/segment` reaches
/// an rclpy subscriber that joins after it was played — and takes `--topics`, `--remap` and
/// `--loop` (the joint states come twice under their new name; the unnamed topic never).
#[test]
fn play_relatches_latched_topics_and_takes_topics_remap_and_loop() {
    use cds_reach::bag::metadata::qos_entry;
    use cds_reach::bag::ChunkCompression;
    use cds_reach::msgs::cds_reach_msgs::TaskSegment;
    let domain = 44;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("latched_bag");
    let mut w = BagWriter::create_compressed(&bag, ChunkCompression::Zstd).expect("create");
    w.add_topic("/planner/segment", "cds_reach_msgs/msg/TaskSegment", qos_entry(true, true, 1)).expect("topic");
    w.add_topic("/playtest/joint_states", "sensor_msgs/msg/JointState", qos_entry(true, false, 10)).expect("topic");
    w.add_topic("/playtest/unnamed", "sensor_msgs/msg/JointState", qos_entry(true, false, 10)).expect("topic");
    let t0 = 1_000_000_000_000u64;
    let segment = TaskSegment { visual_target_label: "target".into(), ..Default::default() };
    w.write("/planner/segment", t0, &to_raw(&segment).expect("raw").0).expect("write");
    for i in 0..80u64 {
        let js = JointState { header: Header::new(Time::now(), i.to_string()), ..Default::default() };
        let raw = to_raw(&js).expect("raw").0;
        w.write("/playtest/joint_states", t0 + (i + 1) * 100_000_000, &raw).expect("write");
        w.write("/playtest/unnamed", t0 + (i + 1) * 100_000_000, &raw).expect("write");
    }
    w.finish().expect("finish");
    let read = read_with_third_party(&bag);
    for reader in ["rosbags", "mcap_ros2"] {
        assert_eq!(read[reader].as_array().map(|a| a.len()), Some(161), "{reader} reads the zstd chunks");
    }

    let player = |extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_cds_reach"))
            .args(["bag", "play"])
            .arg(&bag)
            .args(["--wait", "0.5", "--topics", "/planner/segment", "/playtest/joint_states"])
            .args(["--remap", "/playtest/joint_states:=/replayed/joint_states"])
            .args(extra)
            .env("ROS_DOMAIN_ID", domain.to_string())
            .spawn()
            .expect("play")
    };
    let listen = |topic: &str, ty: &str, seconds: &str, qos: &str| {
        Peer::spawn(domain, &["listen", topic, ty, "--duration", seconds, "--qos", qos])
    };
    const JS: &str = "sensor_msgs/msg/JointState";

    // once through (8 s): the segment is played at once, this subscriber joins 3 s later
    let mut once = player(&[]);
    let unnamed = listen("/playtest/unnamed", JS, "6", "reliable");
    std::thread::sleep(Duration::from_secs(3));
    let late = listen("/planner/segment", "cds_reach_msgs/msg/TaskSegment", "3", "latched");
    let (late, unnamed) = (late.result(Duration::from_secs(30)), unnamed.result(Duration::from_secs(30)));
    let status = common::wait_for_exit(&mut once, Duration::from_secs(20));
    assert!(status.is_some_and(|s| s.success()), "play once: {status:?}");
    assert!(late["count"].as_u64().unwrap_or(0) >= 1, "the late subscriber got no latched segment: {late}");
    assert_eq!(unnamed["count"].as_u64(), Some(0), "a topic not named by --topics was played: {unnamed}");

    // looped at 4× (2 s a pass) until SIGINT: the remapped joint states come round again
    let replayed = listen("/replayed/joint_states", JS, "6", "reliable");
    replayed.wait_ready(Duration::from_secs(30));
    let mut looped = player(&["--loop", "--rate", "4"]);
    let replayed = replayed.result(Duration::from_secs(30));
    common::interrupt(&looped);
    let status = common::wait_for_exit(&mut looped, Duration::from_secs(10));
    assert!(status.is_some_and(|s| s.success()), "a looping play ends on SIGINT: {status:?}");
    let seqs: Vec<u64> = replayed["seqs"].as_array().expect("seqs").iter().filter_map(|v| v.as_u64()).collect();
    let passes = 1 + seqs.windows(2).filter(|w| w[1] < w[0]).count();
    assert!(seqs.len() >= 100 && passes >= 2, "remapped and looped: {passes} passes, {seqs:?}");
}
