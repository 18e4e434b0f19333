//! The `scanwalk` command line: synthetic buildings, environment models, routes, walks and
//! accessibility evaluations.
//!
//! Exit codes: 0 on success, 2 with a one-line error on stderr for bad input.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

mod evaluate;

use clap::{Parser, Subcommand, ValueEnum};
use glam::DVec3;
use indicatif::{ProgressBar, ProgressStyle};

use evaluate::EvaluateArgs;
use scanwalk::accessibility;
use scanwalk::dhm::{self, Sex};
use scanwalk::gait::{KeyframeDatabase, Speed, Walker};
use scanwalk::plan::region_colour;
use scanwalk::pointenv::io::{
    self, ReadOptions, ScalarField, ScalarValues, Units, UpAxis, WriteOptions,
};
use scanwalk::pointenv::{synth, EnvironmentBuilder, EnvironmentModel, PointClass, PointCloud};
use scanwalk::report::ModelSummary;
use scanwalk::routegraph::{self, plan_route, PlanOptions, RouteProfile, RouteSummary};
use scanwalk::scenario::{places_beside, resolve_place, truth_path, Building, Progress};

#[derive(Parser)]
#[command(
    name = "scanwalk",
    version,
    about = "A digital human walks through a laser-scanned building and measures its accessibility."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Generate a synthetic scanned building and write it with its ground truth
    /// (FILE.truth.json beside the cloud).
    Synth {
        /// The building type.
        #[command(subcommand)]
        kind: BuildingKind,
    },
    /// Build the environment model (Q, walk surfaces W, obstacles) and the route graph.
    Model {
        #[command(flatten)]
        input: CloudArgs,
        /// Write Q with each point's region (colour and `region`/`class` fields) as PLY.
        #[arg(long)]
        ply: Option<PathBuf>,
        /// Print one JSON object instead of the text summary.
        #[arg(long)]
        json: bool,
    },
    /// Plan a route and its target walking trajectory S^0 (the macro level).
    Route {
        #[command(flatten)]
        trip: TripArgs,
        /// Who walks: adult or wheelchair.
        #[arg(long, default_value = "adult")]
        profile: String,
        /// Print one JSON object instead of the text summary.
        #[arg(long)]
        json: bool,
        /// Write a plan view (surfaces, obstacles, graph, cylinders, trajectory) as SVG.
        #[arg(long)]
        svg: Option<PathBuf>,
    },
    /// Walk the digital human step by step along the route (the micro level, B1–B5).
    Walk {
        #[command(flatten)]
        trip: TripArgs,
        /// Stature (m).
        #[arg(long, default_value_t = 1.70)]
        stature: f64,
        /// Sex: f or m (body-segment proportions).
        #[arg(long, default_value = "m")]
        sex: String,
        /// Walking speed: veryslow, slow, free, fast or veryfast.
        #[arg(long, default_value = "free")]
        speed: String,
        /// Largest turn a step (degrees).
        #[arg(long, default_value_t = 40.0)]
        max_turn_deg: f64,
        /// Age group: the walker is that group's evaluation profile with this body, and
        /// with the stature it sets the largest riser walked (`dhm::capacity`).
        #[arg(long, value_enum, default_value = "adult")]
        age: AgeArg,
        /// Write the motion as BVH.
        #[arg(long)]
        bvh: Option<PathBuf>,
        /// Write a plan view of the route as SVG.
        #[arg(long)]
        svg: Option<PathBuf>,
        /// Write the walk in its building as a 3D scene (binary glTF, .glb): the points, the
        /// route, the footprints and the animated digital human.
        #[arg(long)]
        gltf: Option<PathBuf>,
        /// Print one JSON object instead of the text summary.
        #[arg(long)]
        json: bool,
    },
    /// Evaluate accessibility: route, walk and criteria under a rule set, with a report.
    /// With no CLOUD: the default synthetic office, built in memory, from `entrance` to
    /// `top` for every profile, reported into out/report.
    Evaluate {
        /// The point cloud; none: the default synthetic office.
        cloud: Option<PathBuf>,
        /// Start: `X,Y,Z` in metres, or a place name (default with no CLOUD: entrance).
        #[arg(long, allow_hyphen_values = true)]
        from: Option<String>,
        /// Goal: `X,Y,Z` in metres, or a place name (default with no CLOUD: top).
        #[arg(long, allow_hyphen_values = true)]
        to: Option<String>,
        /// Who: adult, elderly, child, wheelchair, or all (default: all with no CLOUD,
        /// adult otherwise).
        #[arg(long)]
        profile: Option<String>,
        /// Rule set: ada2010 or japan.
        #[arg(long, default_value = "ada2010")]
        rules: String,
        /// Write the report (report.json, summary.txt, plan and stick pictures) into DIR
        /// (default with no CLOUD: out/report).
        #[arg(long)]
        report: Option<PathBuf>,
        /// Print JSON (one object for one profile, an array for several) instead of text.
        #[arg(long)]
        json: bool,
        /// Whole-building mode: every named place to --to (default: entrance), or without
        /// named places every large floor region to --to, for every profile in parallel.
        #[arg(long)]
        building: bool,
        /// Points of the default synthetic office.
        #[arg(long, default_value_t = scanwalk::scenario::DEFAULT_POINTS)]
        points: usize,
        /// Leave the 3D scene (scene.glb) and its viewer (index.html) out of the report.
        #[arg(long)]
        no_scene: bool,
        #[command(flatten)]
        read: ReadArgs,
    },
}

/// How to read a cloud and the voxel size of its model.
#[derive(clap::Args)]
struct ReadArgs {
    /// Voxel size of Q (m).
    #[arg(long, default_value_t = EnvironmentBuilder::default().voxel_size_m)]
    voxel: f64,
    /// Units of the file's coordinates: m, mm, cm, ft or us-ft.
    #[arg(long, default_value = "m")]
    units: Units,
    /// The file's up axis: x, y, z, -x, -y or -z.
    #[arg(long, default_value = "z", allow_hyphen_values = true)]
    up: UpAxis,
}

impl ReadArgs {
    fn options(&self) -> ReadOptions {
        ReadOptions { units: self.units, up: self.up, ..ReadOptions::default() }
    }

    fn builder(&self) -> EnvironmentBuilder {
        EnvironmentBuilder { voxel_size_m: self.voxel, ..EnvironmentBuilder::default() }
    }
}

/// The point cloud and how to read it.
#[derive(clap::Args)]
struct CloudArgs {
    /// The point cloud (.ply, .pcd, .las, .laz, .e57, .xyz, .txt, .csv).
    cloud: PathBuf,
    #[command(flatten)]
    read: ReadArgs,
}

/// A cloud and a start and goal on it.
#[derive(clap::Args)]
struct TripArgs {
    #[command(flatten)]
    input: CloudArgs,
    /// Start: `X,Y,Z` in metres, or a place name from the truth file beside the cloud.
    #[arg(long, allow_hyphen_values = true)]
    from: String,
    /// Goal: `X,Y,Z` in metres, or a place name.
    #[arg(long, allow_hyphen_values = true)]
    to: String,
}

impl TripArgs {
    /// Start and goal as points.
    fn endpoints(&self) -> Result<(DVec3, DVec3)> {
        let places = places_beside(&self.input.cloud);
        Ok((resolve_place(&places, &self.from)?, resolve_place(&places, &self.to)?))
    }
}

#[derive(Subcommand)]
enum BuildingKind {
    /// The two-storey office: rooms, corridor, doors of several widths, furniture, a stair,
    /// a 1:12 ramp and a short steep ramp.
    Office {
        #[command(flatten)]
        scan: SynthArgs,
    },
    /// A stand-alone stair case (straight, L, U or winder) between a bottom and a top
    /// floor; places `bottom`, `top` (and `landing`).
    Stair {
        #[command(flatten)]
        stair: StairArgs,
        #[command(flatten)]
        scan: SynthArgs,
    },
}

/// How much to scan and where to write it.
#[derive(clap::Args)]
struct SynthArgs {
    /// Number of scanned points (100 k to 10 M+).
    #[arg(long, default_value_t = 1_000_000)]
    points: usize,
    /// Random seed: the same seed gives the same cloud.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output cloud (.ply, .pcd, .las, .laz, .e57, .xyz, .csv).
    #[arg(long)]
    out: PathBuf,
    /// Write the centres of the occupied voxels of this side (m) instead of the scanned
    /// points, on the grid anchored at the origin: the cloud as an OctoMap export or a
    /// grid-subsampled cloud delivers it.
    #[arg(long)]
    voxel_centres: Option<f64>,
}

/// The stair case's shape and sizes (metres); see `pointenv::synth::StairSpec`.
#[derive(clap::Args)]
struct StairArgs {
    /// Plan shape.
    #[arg(long, value_enum, default_value = "l")]
    shape: ShapeArg,
    /// Which way an L, U or winder stair turns, walking up.
    #[arg(long, value_enum, default_value = "left")]
    turn: TurnArg,
    /// Riser height (0.05–0.30 m).
    #[arg(long, default_value_t = 0.175)]
    riser: f64,
    /// Going, riser to riser on the walking line (0.10–0.50 m).
    #[arg(long, default_value_t = 0.26)]
    going: f64,
    /// Clear width (0.4–3.0 m).
    #[arg(long, default_value_t = 1.0)]
    width: f64,
    /// Sides with a wall (an open side has no wall and no rail).
    #[arg(long, value_enum, default_value = "both")]
    walls: WallsArg,
    /// Number of risers (default 14, or from --total-rise).
    #[arg(long, conflicts_with = "total_rise")]
    risers: Option<u32>,
    /// Height from the bottom to the top floor (m); the riser is adjusted to it.
    #[arg(long)]
    total_rise: Option<f64>,
    /// Open risers: tread slabs with gaps between them.
    #[arg(long)]
    open_risers: bool,
    /// Rotation about the vertical (degrees, anticlockwise); 0: the first flight rises +x.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    rotation: f64,
}

#[derive(Clone, Copy, ValueEnum)]
enum ShapeArg {
    Straight,
    L,
    U,
    Winder,
}

#[derive(Clone, Copy, ValueEnum)]
enum AgeArg {
    Adult,
    #[value(alias = "elderly")]
    Older,
    Child,
}

#[derive(Clone, Copy, ValueEnum)]
enum TurnArg {
    Left,
    Right,
}

#[derive(Clone, Copy, ValueEnum)]
enum WallsArg {
    None,
    Left,
    Right,
    Both,
}

impl StairArgs {
    fn spec(&self) -> synth::StairSpec {
        use synth::{StairShape, Turn, Walls};
        synth::StairSpec {
            shape: match self.shape {
                ShapeArg::Straight => StairShape::Straight,
                ShapeArg::L => StairShape::L,
                ShapeArg::U => StairShape::U,
                ShapeArg::Winder => StairShape::Winder,
            },
            turn: match self.turn {
                TurnArg::Left => Turn::Left,
                TurnArg::Right => Turn::Right,
            },
            riser_m: self.riser,
            risers: self.risers,
            total_rise_m: self.total_rise,
            going_m: self.going,
            width_m: self.width,
            walls: match self.walls {
                WallsArg::None => Walls::None,
                WallsArg::Left => Walls::Left,
                WallsArg::Right => Walls::Right,
                WallsArg::Both => Walls::Both,
            },
            open_risers: self.open_risers,
            rotation_deg: self.rotation,
            ..synth::StairSpec::default()
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Synth { kind: BuildingKind::Office { scan } } => {
            synth_write("the synthetic office", &scan, || synth::office(scan.points, scan.seed))
        }
        Command::Synth { kind: BuildingKind::Stair { stair, scan } } => {
            synth_write("the synthetic stair case", &scan, || {
                synth::stair_case(stair.spec(), scan.points, scan.seed)
            })
        }
        Command::Model { input, ply, json } => model(&input, ply.as_deref(), json),
        Command::Route { trip, profile, json, svg } => route(&trip, &profile, json, svg.as_deref()),
        Command::Walk { trip, stature, sex, speed, max_turn_deg, age, bvh, svg, gltf, json } => {
            let body = BodyArgs { stature, sex, speed, max_turn_deg, age };
            let out =
                WalkOutputs { bvh: bvh.as_deref(), svg: svg.as_deref(), gltf: gltf.as_deref() };
            walk(&trip, &body, &out, json)
        }
        Command::Evaluate {
            cloud,
            from,
            to,
            profile,
            rules,
            report,
            json,
            building,
            points,
            no_scene,
            read,
        } => {
            let args =
                EvaluateArgs { from, to, profile, rules, report, json, building, points, no_scene };
            evaluate::run(cloud.as_deref(), &read, &args)
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("scanwalk: {e}");
            ExitCode::from(2)
        }
    }
}

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

/// Scans a synthetic building with `make` and writes the cloud and its truth.
fn synth_write(
    what: &str,
    scan: &SynthArgs,
    make: impl FnOnce() -> scanwalk::pointenv::Result<(PointCloud, synth::BuildingTruth)>,
) -> Result<()> {
    let out = scan.out.as_path();
    let spinner = stage_spinner(&format!("scanning {what}"));
    let (mut cloud, truth) = make()?;
    if let Some(size) = scan.voxel_centres {
        spinner.set_message("voxel centres");
        cloud = synth::voxel_centres(&cloud, size)?;
    }
    spinner.set_message("writing");
    ensure_parent(out)?;
    io::write_cloud(out, &cloud, &WriteOptions::default())?;
    let truth_path = truth_path(out);
    let json = serde_json::to_string_pretty(&truth)?;
    std::fs::write(&truth_path, json).map_err(|e| format!("{}: {e}", truth_path.display()))?;
    spinner.finish_and_clear();
    eprintln!(
        "wrote {} points to {} and the truth to {}",
        cloud.len(),
        out.display(),
        truth_path.display()
    );
    Ok(())
}

/// A progress bar of bytes with `msg` before it.
fn progress_bar(msg: &str) -> ProgressBar {
    let bar = ProgressBar::new(0).with_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(msg.to_string());
    bar
}

/// Read `path` and build its model and route graph, with a progress bar; the stages'
/// seconds start with `read` and end with `graph`.
fn load(path: &Path, read: &ReadArgs) -> Result<Building> {
    let bar = progress_bar(&format!("reading {}", path.display()));
    let building = Building::read(path, &read.options(), &read.builder(), &mut |p| match p {
        Progress::Reading { done, total } => {
            bar.set_length(total);
            bar.set_position(done);
        }
        Progress::Stage(stage) => bar.set_message(format!("model: {stage}")),
    })?;
    bar.finish_and_clear();
    Ok(building)
}

fn model(input: &CloudArgs, ply: Option<&Path>, json: bool) -> Result<()> {
    let b = load(&input.cloud, &input.read)?;
    if let Some(path) = ply {
        ensure_parent(path)?;
        write_q(&b.model, path)?;
    }
    let mut summary = ModelSummary::new(&b.model, b.points_read, b.points_dropped, &b.seconds);
    let graph = &b.graph;
    summary.graph_nodes = Some(graph.nodes().len());
    summary.graph_edges = Some(graph.edges().len());
    if json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print_model(&summary);
    }
    Ok(())
}

fn route(trip: &TripArgs, profile: &str, json: bool, svg: Option<&Path>) -> Result<()> {
    let cost = RouteProfile::preset(profile)
        .ok_or_else(|| format!("unknown profile `{profile}` (use adult or wheelchair)"))?;
    let (start, goal) = trip.endpoints()?;
    let Building { model, graph, mut seconds, .. } = load(&trip.input.cloud, &trip.input.read)?;
    let t = Instant::now();
    let plan = plan_route(&model, &graph, start, goal, &cost, &PlanOptions::default());
    seconds.push(("route".to_string(), t.elapsed().as_secs_f64()));
    if let (Some(path), Ok(p)) = (svg, &plan) {
        ensure_parent(path)?;
        routegraph::svg::write_plan(path, &model, &graph, Some(&p.route), Some(&p.trajectory))?;
    }
    // Endpoints off every walk surface are bad input; an unreachable goal is an answer.
    if let Err(e @ routegraph::Error::OffSurface { .. }) = &plan {
        return Err(e.to_string().into());
    }
    let summary = RouteSummary::from_result(profile, &plan);
    if json {
        let mut value = serde_json::to_value(&summary)?;
        if let Some(obj) = value.as_object_mut() {
            obj.insert("seconds".into(), seconds_json(&seconds));
        }
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    match &plan {
        Ok(p) => println!(
            "{profile}: reachable, {:.2} m, rise {:+.2} m, {} steps up, {} down, \
             narrowest half-width {:.2} m, {} trajectory points",
            summary.length_m.unwrap_or(0.0),
            summary.rise_m.unwrap_or(0.0),
            summary.steps_up.unwrap_or(0),
            summary.steps_down.unwrap_or(0),
            summary.min_clearance_m.unwrap_or(0.0),
            p.trajectory.points.len()
        ),
        Err(e) => println!("{profile}: not reachable: {e}"),
    }
    Ok(())
}

/// Who walks, and how.
struct BodyArgs {
    stature: f64,
    sex: String,
    speed: String,
    max_turn_deg: f64,
    age: AgeArg,
}

/// The files `scanwalk walk` writes.
struct WalkOutputs<'a> {
    bvh: Option<&'a Path>,
    svg: Option<&'a Path>,
    gltf: Option<&'a Path>,
}

fn walk(trip: &TripArgs, who: &BodyArgs, out: &WalkOutputs, json: bool) -> Result<()> {
    let sex = match who.sex.to_ascii_lowercase().as_str() {
        "f" | "female" => Sex::Female,
        "m" | "male" => Sex::Male,
        other => return Err(format!("unknown sex `{other}` (use f or m)").into()),
    };
    let speed = Speed::from_name(&who.speed).ok_or_else(|| {
        format!("unknown speed `{}` (use veryslow, slow, free, fast or veryfast)", who.speed)
    })?;
    if !(who.max_turn_deg > 0.0 && who.max_turn_deg <= 180.0) {
        return Err(format!("--max-turn-deg {} must be in (0, 180]", who.max_turn_deg).into());
    }
    // The walker is its age group's evaluation profile with this body: the route and the
    // walk then test the one largest riser that profile derives from the body.
    let preset = match who.age {
        AgeArg::Adult => accessibility::Profile::adult(),
        AgeArg::Older => accessibility::Profile::elderly(),
        AgeArg::Child => accessibility::Profile::child(),
    };
    let walker_profile = accessibility::Profile {
        stature_m: who.stature,
        sex,
        speed,
        max_turn_deg: who.max_turn_deg,
        ..preset
    };
    let body = walker_profile.body()?;
    let route_profile = walker_profile.route_profile();
    let (start, goal) = trip.endpoints()?;
    let Building { model, graph, mut seconds, .. } = load(&trip.input.cloud, &trip.input.read)?;
    let t = Instant::now();
    let plan = plan_route(&model, &graph, start, goal, &route_profile, &PlanOptions::default())?;
    seconds.push(("route".to_string(), t.elapsed().as_secs_f64()));
    if let Some(path) = out.svg {
        ensure_parent(path)?;
        let (route, s0) = (Some(&plan.route), Some(&plan.trajectory));
        routegraph::svg::write_plan(path, &model, &graph, route, s0)?;
    }
    let walker = Walker::new(body, KeyframeDatabase::bundled_for(walker_profile.age)?, speed)?;
    let options = walker_profile.walk_options();
    let spinner = stage_spinner("walking");
    let walked = walker.walk(&model, &plan.trajectory.points, &options)?;
    spinner.finish_and_clear();
    if let Some(path) = out.gltf {
        let trip = scanwalk::scene::Trip {
            from: start,
            to: goal,
            findings: &[],
            plan: Some(&plan),
            refused_way: None,
            walk: Some(&walked),
            body: Some(walker.body()),
        };
        scanwalk::scene::write_glb(path, &model, &[trip], &Default::default())?;
    }
    if let Some(path) = out.bvh {
        ensure_parent(path)?;
        dhm::bvh::write_bvh_file(
            walker.body().skeleton(),
            &walked.motion,
            &Default::default(),
            path,
        )?;
    }
    let summary = walked.summary();
    let mut value = serde_json::to_value(&summary)?;
    if let Some(obj) = value.as_object_mut() {
        let mut all: Vec<(String, f64)> = seconds;
        all.extend(summary.seconds.iter().map(|(k, v)| (k.clone(), *v)));
        obj.insert("seconds".into(), seconds_json(&all));
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        println!(
            "{}: {} steps, {:.2} m in {:.1} s, largest turn {:.0}°{}",
            if summary.reached { "reached" } else { "stopped" },
            summary.steps,
            summary.path_length_m,
            summary.walk_time_s,
            summary.max_turn_deg,
            summary.stop.as_ref().map(|r| format!(" ({r})")).unwrap_or_default()
        );
    }
    Ok(())
}

/// Create the folder an output file goes into, so `--svg out/plan.svg` works on a fresh
/// checkout.
fn ensure_parent(path: &Path) -> Result<()> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()).into())
        }
        _ => Ok(()),
    }
}

fn seconds_json(seconds: &[(String, f64)]) -> serde_json::Value {
    serde_json::Value::Object(seconds.iter().map(|(k, v)| (k.clone(), (*v).into())).collect())
}

fn print_model(s: &ModelSummary) {
    println!(
        "points read {} (dropped {}), Q {} points",
        s.points_read, s.points_dropped, s.q_points
    );
    println!(
        "walk surfaces: {} regions, {:.1} m²; obstacles: {} points",
        s.regions.len(),
        s.walkable_area_m2,
        s.obstacle_points
    );
    println!(
        "{:>4} {:>8} {:>9} {:>9} {:>7}  centroid",
        "id", "points", "area m²", "height m", "slope°"
    );
    for r in s.regions.iter().take(30) {
        println!(
            "{:>4} {:>8} {:>9.2} {:>9.3} {:>7.2}  ({:.2}, {:.2}, {:.2})",
            r.id,
            r.points,
            r.area_m2,
            r.height_m,
            r.slope_deg,
            r.centroid[0],
            r.centroid[1],
            r.centroid[2]
        );
    }
    if s.regions.len() > 30 {
        println!("  … and {} smaller regions (--json lists all)", s.regions.len() - 30);
    }
    let stages: Vec<String> =
        s.seconds.iter().map(|(k, v)| format!("{k} {:.3}", v.as_f64().unwrap_or(0.0))).collect();
    println!("seconds: {}", stages.join(", "));
}

/// Q with colours by region (obstacles dark red, other points grey) and `region`
/// (-1 outside W) and `class` (0 other, 1 walk, 2 obstacle) fields.
fn write_q(model: &EnvironmentModel, path: &Path) -> Result<()> {
    let classes = model.classes();
    let region: Vec<i32> = classes
        .iter()
        .map(|c| match c {
            PointClass::Walk(r) => *r as i32,
            _ => -1,
        })
        .collect();
    let class: Vec<u8> = classes
        .iter()
        .map(|c| match c {
            PointClass::Other => 0,
            PointClass::Walk(_) => 1,
            PointClass::Obstacle => 2,
        })
        .collect();
    let colors = classes
        .iter()
        .map(|c| match c {
            PointClass::Walk(r) => region_colour(*r),
            PointClass::Obstacle => [110, 20, 20],
            PointClass::Other => [170, 170, 170],
        })
        .collect();
    let cloud = PointCloud { positions: model.q().to_vec(), intensity: None, colors: Some(colors) };
    let fields = [
        ScalarField { name: "region", values: ScalarValues::I32(&region) },
        ScalarField { name: "class", values: ScalarValues::U8(&class) },
    ];
    io::write_cloud(
        path,
        &cloud,
        &WriteOptions { extra_fields: &fields, ..WriteOptions::default() },
    )?;
    Ok(())
}

fn stage_spinner(msg: &str) -> ProgressBar {
    let s = ProgressBar::new_spinner();
    s.set_message(msg.to_string());
    s.enable_steady_tick(std::time::Duration::from_millis(120));
    s
}
