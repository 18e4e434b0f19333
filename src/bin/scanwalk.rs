//! The `scanwalk` command line: synthetic buildings and environment models.
//!
//! Exit codes: 0 on success, 2 with a one-line error on stderr for bad input.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};

use scanwalk::plan::region_colour;
use scanwalk::pointenv::io::{
    self, ReadOptions, ScalarField, ScalarValues, Units, UpAxis, WriteOptions,
};
use scanwalk::pointenv::{synth, EnvironmentBuilder, EnvironmentModel, PointClass, PointCloud};
use scanwalk::report::ModelSummary;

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
        #[arg(value_enum)]
        kind: BuildingKind,
        /// Number of scanned points (100 k to 10 M+).
        #[arg(long, default_value_t = 1_000_000)]
        points: usize,
        /// Random seed: the same seed gives the same cloud.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output cloud (.ply, .pcd, .las, .laz, .e57, .xyz, .csv).
        #[arg(long)]
        out: PathBuf,
    },
    /// Build the environment model (Q, walk surfaces W, obstacles) from a point cloud.
    Model {
        /// The point cloud (.ply, .pcd, .las, .laz, .e57, .xyz, .txt, .csv).
        cloud: PathBuf,
        /// Voxel size of Q (m).
        #[arg(long, default_value_t = EnvironmentBuilder::default().voxel_size)]
        voxel: f64,
        /// Units of the file's coordinates: m, mm, cm, ft or us-ft.
        #[arg(long, default_value = "m")]
        units: Units,
        /// The file's up axis: x, y, z, -x, -y or -z.
        #[arg(long, default_value = "z", allow_hyphen_values = true)]
        up: UpAxis,
        /// Write Q with each point's region (colour and `region`/`class` fields) as PLY.
        #[arg(long)]
        ply: Option<PathBuf>,
        /// Print one JSON object instead of the text summary.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum BuildingKind {
    /// The two-storey office: rooms, corridor, doors of several widths, furniture, a stair,
    /// a 1:12 ramp and a short steep ramp.
    Office,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Synth { kind: BuildingKind::Office, points, seed, out } => {
            synth_office(points, seed, &out)
        }
        Command::Model { cloud, voxel, units, up, ply, json } => {
            model(&cloud, voxel, units, up, ply.as_deref(), json)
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

fn synth_office(points: usize, seed: u64, out: &Path) -> Result<()> {
    let spinner = stage_spinner("scanning the synthetic office");
    let (cloud, truth) = synth::office(points, seed)?;
    spinner.set_message("writing");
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

/// `b.ply` → `b.ply.truth.json`.
fn truth_path(cloud: &Path) -> PathBuf {
    let mut name = cloud.as_os_str().to_owned();
    name.push(".truth.json");
    PathBuf::from(name)
}

fn model(
    cloud: &Path,
    voxel: f64,
    units: Units,
    up: UpAxis,
    ply: Option<&Path>,
    json: bool,
) -> Result<()> {
    let opts = ReadOptions { units, up, ..ReadOptions::default() };
    let bar = ProgressBar::new(0).with_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(format!("reading {}", cloud.display()));
    let t = Instant::now();
    let read = io::read_cloud_with_progress(cloud, &opts, &mut |done, total| {
        bar.set_length(total);
        bar.set_position(done);
    })?;
    let read_seconds = t.elapsed().as_secs_f64();
    bar.finish_and_clear();

    let spinner = stage_spinner("building the model");
    let builder = EnvironmentBuilder { voxel_size: voxel, ..EnvironmentBuilder::default() };
    let model = builder.build_with_progress(&read.cloud, &mut |stage| {
        spinner.set_message(format!("model: {stage}"))
    })?;
    spinner.finish_and_clear();

    if let Some(path) = ply {
        write_q(&model, path)?;
    }
    let summary = ModelSummary::new(&model, read.points_read, read.points_dropped, read_seconds);
    if json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print_model(&summary);
    }
    Ok(())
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
