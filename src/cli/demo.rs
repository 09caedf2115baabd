//! `cds_reach demo`: the README's main job.
//!
//! Until the closed CDS loop lands, a scripted run of the suite's real parts: `icub_sim`
//! and `vision_segmentation` run as their own processes; this node points the gaze at
//! the target (gaze kinematics) and moves the palm above it (IK, minimum-jerk in joint
//! space); the vision node's estimates are printed beside the simulator's truth as they
//! converge; an rclpy listener (ROS 2 Jazzy, its own process) counts joint states and
//! images; everything is recorded into a rosbag2 bag; both eye images are saved with the
//! detected blobs drawn, with their log-polar views. The scripted motion uses the scene
//! file's target position; the simulator's truth is only printed and recorded.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::Context as _;
use clap::Args;
use nalgebra::{Point3, SVector};

use crate::bag::record::{record, RecordOptions};
use crate::bag::BagReader;
use crate::msgs::cds_reach_msgs::{ObjectEstimates, SimGroundTruth};
use crate::msgs::sensor_msgs::{Image, JointState};
use crate::robot::names;
use crate::robot::solve::gaze::{GazeKinematics, HeadJoints};
use crate::robot::{Icub, IkSettings, IkSolver};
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

/// Height of the wine glass's volume centroid above its foot [m].
const TARGET_CENTROID_Z: f64 = 0.076;

fn print_estimates(t: f64, objects: &ObjectEstimates, truth: &SimGroundTruth) {
    for o in &objects.objects {
        let Some(i) = truth.object_names.iter().position(|n| *n == o.label) else { continue };
        let g = truth.object_poses[i].position;
        let gz = g.z + if o.label == "target" { TARGET_CENTROID_Z } else { 0.06 };
        let p = o.position;
        let err = ((p.x - g.x).powi(2) + (p.y - g.y).powi(2) + (p.z - gz).powi(2)).sqrt() * 1e3;
        println!(
            "{t:7.1} | {:8} | ({:6.3}, {:6.3}, {:6.3})        | ({:6.3}, {:6.3}, {:6.3}) | {:10} | {}",
            o.label,
            p.x,
            p.y,
            p.z,
            g.x,
            g.y,
            gz,
            if err.is_finite() { format!("{err:.1}") } else { "-".into() },
            o.status_text
        );
    }
}

/// Saves the eye image with the detected blob centroids and its log-polar view (with the
/// same centroids mapped into it).
fn save_views(dir: &Path, side: &str, img: &Image, objects: Option<&ObjectEstimates>) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(crate::paths::config_dir().join("vision_pipeline.yaml"))?;
    let config = crate::vision::pipeline::StereoPipelineConfig::from_yaml(&text).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut map = crate::vision::log_polar::LogPolarMap::new(img.width, img.height, &config.log_polar)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let view =
        crate::vision::image_view::ImageView::rgb8(&img.encoding, img.width, img.height, img.step as usize, &img.data)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut lp = vec![0u8; map.len() * 3];
    map.sample_rgb(&view, &mut lp);
    let (rings, wedges) = (map.rings(), map.wedges());
    let mut cart = img.clone();
    for o in objects.map(|o| o.objects.as_slice()).unwrap_or(&[]) {
        let c = if side == "left" { o.centroid_left } else { o.centroid_right };
        if !c[0].is_finite() {
            continue;
        }
        draw_cross(&mut cart.data, img.width as usize, img.height as usize, c[0], c[1], 6);
        let (ring, wedge) = map.from_cartesian(c[0], c[1]);
        draw_cross(&mut lp, rings, wedges, ring, wedge, 4);
    }
    save_png(&dir.join(format!("{side}_eye.png")), &cart)?;
    let lp_img = Image { width: rings as u32, height: wedges as u32, step: 3 * rings as u32, data: lp, ..img.clone() };
    save_png(&dir.join(format!("{side}_log_polar.png")), &lp_img)
}

/// A white cross with a black outline at (x, y) in an rgb8 buffer.
fn draw_cross(rgb: &mut [u8], w: usize, h: usize, x: f64, y: f64, arm: i64) {
    let (cx, cy) = (x.round() as i64, y.round() as i64);
    let mut put = |px: i64, py: i64, v: u8| {
        if (0..w as i64).contains(&px) && (0..h as i64).contains(&py) {
            let i = 3 * (py as usize * w + px as usize);
            rgb[i..i + 3].fill(v);
        }
    };
    for (offsets, v) in [(&[-1i64, 1][..], 0u8), (&[0i64][..], 255u8)] {
        for d in -arm..=arm {
            for &o in offsets {
                put(cx + d, cy + o, v);
                put(cx + o, cy + d, v);
            }
        }
    }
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
    let vision_params = crate::paths::config_dir().join("vision_segmentation.yaml");
    let _vision = Process(
        Command::new(sibling_binary("vision_segmentation")?)
            .args(["--ros-args", "--params-file"])
            .arg(&vision_params)
            .spawn()
            .context("start vision_segmentation")?,
    );
    let js_listener = spawn_listener("/icub/joint_states", "sensor_msgs/msg/JointState", listen_secs)?;
    let img_listener = spawn_listener("/icub/cam/right/image_raw", "sensor_msgs/msg/Image", listen_secs)?;

    let mut shell = NodeShell::start_with_args("cds_reach_demo", vec![], Vec::<String>::new())?;
    let mut js_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData)?;
    let mut img_in = shell.inbox::<Image>("/icub/cam/right/image_raw", QosPreset::SensorData)?;
    let mut left_img_in = shell.inbox::<Image>("/icub/cam/left/image_raw", QosPreset::SensorData)?;
    let mut objects_in = shell.inbox::<ObjectEstimates>("/vision/objects", QosPreset::Command)?;
    let mut gt_in = shell.inbox::<SimGroundTruth>("/icub/sim/ground_truth", QosPreset::Command)?;
    let head_pub = shell.publisher::<JointState>("/icub/head/command", QosPreset::Command)?;
    let torso_pub = shell.publisher::<JointState>("/icub/torso/command", QosPreset::Command)?;
    let arm_pub = shell.publisher::<JointState>("/icub/right_arm/command", QosPreset::Command)?;

    let recorder_ctx = crate::ros::domain::context_from_env()?;
    let shutdown = shell.shutdown.clone();
    let rec_opts = RecordOptions {
        regex: Some(regex::Regex::new("^/(icub|vision)/")?),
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
    // Over the obstacle, not through it: a via point 12 cm above the table's objects.
    let via = Point3::new((goal.x + bowl.x) / 2.0, (goal.y + 0.22) / 2.0, scene.table.top_z() + 0.22);
    let q_via = *solver.solve(&via, &q0, &q0).q();
    // The head rides on the torso: fixate for the torso the reach ends in.
    let look = gaze.fixate(&[q1[0], q1[1], q1[2]], &bowl, &head0, 1e-3);

    let start = Instant::now();
    let move_secs = (args.duration * 0.6).max(1.0);
    let mut last_img: Option<Image> = None;
    let mut last_left: Option<Image> = None;
    let mut last_objects: Option<ObjectEstimates> = None;
    let mut last_print = Instant::now();
    println!("  t [s] | object   | vision estimate (x, y, z) [m] | simulator truth [m]     | error [mm] | status");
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
        // Arm: start → via (first half of the move) → goal (second half).
        let phase = start.elapsed().as_secs_f64() / move_secs;
        let (qa, qb, sa) =
            if phase < 0.5 { (&q0, &q_via, min_jerk(2.0 * phase)) } else { (&q_via, &q1, min_jerk(2.0 * phase - 1.0)) };
        let q: Vec<f64> = (0..10).map(|k| qa[k] + sa * (qb[k] - qa[k])).collect();
        let _ = torso_pub.publish(joint_command(&reach_names[..3], &q[..3]));
        let _ = arm_pub.publish(joint_command(&reach_names[3..], &q[3..]));
        sent += 1;
        if let Some(i) = img_in.latest() {
            last_img = Some(i);
        }
        if let Some(i) = left_img_in.latest() {
            last_left = Some(i);
        }
        if let Some(g) = gt_in.latest() {
            last_gt = Some(g);
        }
        if let Some(o) = objects_in.latest() {
            last_objects = Some(o);
        }
        if last_print.elapsed() > Duration::from_millis(700) {
            last_print = Instant::now();
            if let (Some(o), Some(g)) = (&last_objects, &last_gt) {
                print_estimates(start.elapsed().as_secs_f64(), o, g);
            }
        }
        js_in.drain(|_, _| {});
        std::thread::sleep(Duration::from_millis(10));
    }
    let meta = recorder.join().map_err(|_| anyhow::anyhow!("recorder thread panicked"))??;
    let got_js = listener_count(js_listener)?;
    let got_img = listener_count(img_listener)?;
    for (img, name) in [(&last_left, "left"), (&last_img, "right")] {
        if let Some(img) = img {
            save_views(&args.out, name, img, last_objects.as_ref())?;
        }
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
         images: {}/{{left,right}}_eye.png, {{left,right}}_log_polar.png\n",
        scene.name,
        args.duration,
        look.retinal_error,
        look.fixated,
        bag_dir.display(),
        meta.message_count,
        meta.topics_with_message_count.len(),
        args.out.display(),
    );
    print!("{report}");
    print!("{}", BagReader::open(&bag_dir)?.info());
    std::fs::write(args.out.join("report.txt"), report)?;
    Ok(())
}
