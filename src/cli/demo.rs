//! `cds_reach demo`: the README's main job.
//!
//! Until the closed CDS loop lands, a scripted smoke run of the suite's real parts:
//! `icub_sim` runs the default scene in its own process; this node looks at the target
//! (gaze kinematics) and moves the palm above it (IK, minimum-jerk in joint space) by
//! publishing joint commands; an rclpy listener (ROS 2 Jazzy, its own process) counts
//! the joint states and camera images; everything is recorded into a rosbag2 bag; the
//! last right-eye image is saved as PNG. The target position comes from the scene file,
//! never from the simulator's ground truth (which is only recorded for the report).

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::Context as _;
use clap::Args;
use nalgebra::{Point3, SVector};

use crate::bag::record::{record, RecordOptions};
use crate::bag::BagReader;
use crate::kin::gaze::{GazeKinematics, HeadJoints};
use crate::kin::joint_names as names;
use crate::kin::{Icub, IkSettings, IkSolver};
use crate::msgs::cds_reach_msgs::SimGroundTruth;
use crate::msgs::sensor_msgs::{Image, JointState};
use crate::ros::{NodeShell, QosPreset};
use crate::sim::Scene;

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Seconds of the scripted run (sim runs in real time).
    #[arg(long, default_value_t = 8.0)]
    pub duration: f64,
    /// Scene file.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Output folder for the bag, the images and the report.
    #[arg(long, default_value = "out/demo")]
    pub out: PathBuf,
}

struct Process(Child);
impl Drop for Process {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn sibling_binary(name: &str) -> anyhow::Result<PathBuf> {
    let exe = std::env::current_exe()?;
    let p = exe.parent().context("no folder of the executable")?.join(name);
    anyhow::ensure!(p.exists(), "{} not found next to {} (cargo build --bins)", p.display(), exe.display());
    Ok(p)
}

fn spawn_listener(topic: &str, ty: &str, secs: f64) -> anyhow::Result<Child> {
    let repo = crate::paths::repo_root();
    Ok(Command::new(crate::paths::venv_python())
        .arg(repo.join("tests/peers/rclpy_peer.py"))
        .args(["listen", topic, ty, "--qos", "sensor", "--duration", &format!("{secs}")])
        .arg("--node-name")
        .arg(format!("demo_listener_{}", topic.replace('/', "_").trim_matches('_')))
        .env("FASTRTPS_DEFAULT_PROFILES_FILE", repo.join("config/fastdds_large_messages.xml"))
        .stdout(Stdio::piped())
        .spawn()?)
}

fn listener_count(child: Child) -> anyhow::Result<u64> {
    let out = child.wait_with_output()?;
    for line in BufReader::new(&out.stdout[..]).lines().map_while(Result::ok) {
        if let Ok(v) = serde_json::from_str::<serde_json::Value>(&line) {
            if let Some(n) = v.pointer("/result/count").and_then(|n| n.as_u64()) {
                return Ok(n);
            }
        }
    }
    anyhow::bail!("the rclpy listener printed no result")
}

fn save_png(path: &Path, img: &Image) -> anyhow::Result<()> {
    let file = std::fs::File::create(path)?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), img.width, img.height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header()?.write_image_data(&img.data)?;
    Ok(())
}

fn joint_command(names: &[&str], q: &[f64]) -> JointState {
    JointState { name: names.iter().map(|s| s.to_string()).collect(), position: q.to_vec(), ..Default::default() }
}

/// Minimum-jerk blend 0 → 1 over s ∈ [0, 1].
fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

pub fn run(args: DemoArgs) -> anyhow::Result<()> {
    std::fs::create_dir_all(&args.out)?;
    let scene_file = args.scene.clone().unwrap_or_else(Scene::default_file);
    let scene = Scene::load(&scene_file)?;
    let target =
        scene.objects.iter().find(|o| o.role == crate::sim::scene::Role::Target).context("scene has no target")?;
    let bowl = Point3::new(target.xy[0], target.xy[1], scene.table.top_z() + 0.08);
    let bag_dir = args.out.join(format!("bag_{}", chrono::Utc::now().format("%Y%m%d_%H%M%S")));
    let listen_secs = args.duration + 6.0;

    let _sim = Process(
        Command::new(sibling_binary("icub_sim")?)
            .args(["--ros-args", "-p"])
            .arg(format!("scene:={}", scene_file.display()))
            .spawn()
            .context("start icub_sim")?,
    );
    let js_listener = spawn_listener("/icub/joint_states", "sensor_msgs/msg/JointState", listen_secs)?;
    let img_listener = spawn_listener("/icub/cam/right/image_raw", "sensor_msgs/msg/Image", listen_secs)?;

    let mut shell = NodeShell::start_with_args("cds_reach_demo", vec![], Vec::<String>::new())?;
    let mut js_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData)?;
    let mut img_in = shell.inbox::<Image>("/icub/cam/right/image_raw", QosPreset::SensorData)?;
    let mut gt_in = shell.inbox::<SimGroundTruth>("/icub/sim/ground_truth", QosPreset::Command)?;
    let head_pub = shell.publisher::<JointState>("/icub/head/command", QosPreset::Command)?;
    let torso_pub = shell.publisher::<JointState>("/icub/torso/command", QosPreset::Command)?;
    let arm_pub = shell.publisher::<JointState>("/icub/right_arm/command", QosPreset::Command)?;

    let recorder_ctx = crate::ros::domain::context_from_env()?;
    let shutdown = shell.shutdown.clone();
    let rec_opts = RecordOptions {
        regex: Some(regex::Regex::new("^/icub/")?),
        duration: Some(Duration::from_secs_f64(args.duration + 3.0)),
        ..Default::default()
    };
    let bag_for_thread = bag_dir.clone();
    let recorder = std::thread::spawn(move || record(&recorder_ctx, &bag_for_thread, &rec_opts, &shutdown, |_| {}));

    // Wait for the robot.
    let deadline = Instant::now() + Duration::from_secs(20);
    let first = loop {
        if let Some(js) = js_in.latest() {
            break js;
        }
        anyhow::ensure!(Instant::now() < deadline, "no joint states from icub_sim");
        std::thread::sleep(Duration::from_millis(20));
    };
    let at = |js: &JointState, n: &str| js.name.iter().position(|x| x == n).map(|i| js.position[i]).unwrap_or(0.0);

    // Gaze: fixate the bowl; reach: palm 6 cm above the bowl, keeping the joints near the start.
    let icub = Icub::load_default()?;
    let gaze = GazeKinematics::new(&icub)?;
    let head0 = HeadJoints {
        neck_pitch: at(&first, "neck_pitch"),
        neck_roll: at(&first, "neck_roll"),
        neck_yaw: at(&first, "neck_yaw"),
        eyes_tilt: at(&first, "eyes_tilt"),
        eyes_version: at(&first, "eyes_version"),
        eyes_vergence: at(&first, "eyes_vergence"),
    };
    let reach_names: Vec<&str> = names::TORSO.iter().chain(names::RIGHT_ARM.iter()).copied().collect();
    let q0 = SVector::<f64, 10>::from_iterator(reach_names.iter().map(|n| at(&first, n)));
    let solver = IkSolver::new(icub.right_reach_chain()?, IkSettings::default());
    let goal = Point3::new(bowl.x, bowl.y + 0.02, bowl.z + 0.06);
    let q1 = *solver.solve(&goal, &q0, &q0).q();
    // The head rides on the torso: fixate for the torso the reach ends in.
    let look = gaze.fixate(&[q1[0], q1[1], q1[2]], &bowl, &head0, 1e-3);

    let start = Instant::now();
    let move_secs = (args.duration * 0.6).max(1.0);
    let mut last_img: Option<Image> = None;
    let mut last_gt: Option<SimGroundTruth> = None;
    let mut sent = 0u64;
    while start.elapsed().as_secs_f64() < args.duration && !shell.shutdown.requested() {
        let s = min_jerk(start.elapsed().as_secs_f64() / move_secs);
        let h = |a: f64, b: f64| a + s * (b - a);
        let _ = head_pub.publish(joint_command(
            &["neck_pitch", "neck_roll", "neck_yaw", "eyes_tilt", "eyes_version", "eyes_vergence"],
            &[
                h(head0.neck_pitch, look.head.neck_pitch),
                h(head0.neck_roll, look.head.neck_roll),
                h(head0.neck_yaw, look.head.neck_yaw),
                h(head0.eyes_tilt, look.head.eyes_tilt),
                h(head0.eyes_version, look.head.eyes_version),
                h(head0.eyes_vergence, look.head.eyes_vergence),
            ],
        ));
        let q: Vec<f64> = (0..10).map(|k| h(q0[k], q1[k])).collect();
        let _ = torso_pub.publish(joint_command(&reach_names[..3], &q[..3]));
        let _ = arm_pub.publish(joint_command(&reach_names[3..], &q[3..]));
        sent += 1;
        if let Some(i) = img_in.latest() {
            last_img = Some(i);
        }
        if let Some(g) = gt_in.latest() {
            last_gt = Some(g);
        }
        js_in.drain(|_, _| {});
        std::thread::sleep(Duration::from_millis(10));
    }
    let meta = recorder.join().map_err(|_| anyhow::anyhow!("recorder thread panicked"))??;
    let got_js = listener_count(js_listener)?;
    let got_img = listener_count(img_listener)?;
    if let Some(img) = &last_img {
        save_png(&args.out.join("right_eye.png"), img)?;
    }
    let palm_report = match &last_gt {
        Some(g) => {
            let p = g.palm_pose.position;
            let e = ((p.x - goal.x).powi(2) + (p.y - goal.y).powi(2) + (p.z - goal.z).powi(2)).sqrt();
            format!(
                "palm at ({:.3}, {:.3}, {:.3}) m, {:.1} mm from the goal; obstacle touched: {}",
                p.x,
                p.y,
                p.z,
                e * 1e3,
                g.obstacle_touched
            )
        }
        None => "no ground truth received".into(),
    };
    let report = format!(
        "demo: icub_sim ({}) + scripted gaze and reach, {:.1} s\n\
         gaze solution: retinal error {:.4} rad, fixated {}\n\
         {palm_report}\n\
         commands sent: {sent} per part\n\
         rclpy (Jazzy) received: {got_js} joint states, {got_img} right-eye images\n\
         bag: {} ({} messages on {} topics)\n\
         image: {}\n",
        scene.name,
        args.duration,
        look.retinal_error,
        look.fixated,
        bag_dir.display(),
        meta.message_count,
        meta.topics_with_message_count.len(),
        args.out.join("right_eye.png").display(),
    );
    print!("{report}");
    print!("{}", BagReader::open(&bag_dir)?.info());
    std::fs::write(args.out.join("report.txt"), report)?;
    Ok(())
}
