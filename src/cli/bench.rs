//! `bristle bench`: run time against error for every knob, printed as a table and written as
//! CSV, JSON and an SVG plot (drawn by [`bristle::bench::plot_svg`]).

use std::fmt::Write as _;

use bristle::bench::{
    knob_sweeps, noise_floor, plot_svg, summarize, sweep_knob_with, DefaultRun, Knob, KnobSummary,
    KnobSweep, NoiseFloor, Row, Settings, DEFAULT_ERROR_LIMIT_MM, NOISE_MM,
};
use bristle::brush::Brush;
use bristle::error::{BristleError, Result};
use bristle::input::{read_recording_with, ReadLimits, Recording};
use bristle::pipeline;
use serde::Serialize;

use super::brush_args::{checked, checked_count, ranges, BrushArgs, DriverArgs};
use super::io::{read_input_limited, write_atomic, write_json};

/// Recordings benched when none are given: every bundled fixture.
const DEFAULT_INPUTS: [&str; 11] = [
    "fixtures/json/example.json",
    "fixtures/json/perfect_freehand_corners.json",
    "fixtures/json/perfect_freehand_hey.json",
    "fixtures/json/perfect_freehand_onePoint.json",
    "fixtures/json/perfect_freehand_waves.json",
    "fixtures/json/perfect_freehand_withDuplicates.json",
    "fixtures/mypaint/painting30sec.dat",
    "fixtures/xopp/synthetic.xopp",
    "fixtures/inkml/synthetic_journal_style.inkml",
    "fixtures/inkml/synthetic_onenote_style.inkml",
    "fixtures/svg/centerlines.svg",
];

/// The recording `--quick` benches when none is given.
const QUICK_INPUT: &str = "fixtures/json/example.json";

#[derive(clap::Args)]
pub struct BenchArgs {
    /// Recordings to bench (default: every bundled fixture).
    #[arg(value_name = "INPUT")]
    pub inputs: Vec<String>,
    /// Fewer settings per knob, one timing per setting, one recording (the first given, else
    /// fixtures/json/example.json).
    #[arg(long)]
    pub quick: bool,
    /// Folder for bench.csv, bench.json and bench.svg.
    #[arg(long, value_name = "DIR", default_value = "bench-out")]
    pub out: String,
    /// Timed repeats per setting (the median is reported), 1..=100.
    #[arg(long, value_name = "N")]
    pub repeats: Option<usize>,
    /// Only these knobs (comma separated): physics_step_mm, stamp_spacing, vertices,
    /// bristles, tolerance_mm.
    #[arg(long, value_name = "KNOBS", value_delimiter = ',')]
    pub knobs: Vec<String>,
    /// Bench even settings whose work estimate passes the render limits, and inputs past the
    /// input caps (see `render --no-limits`).
    #[arg(long)]
    pub no_limits: bool,
    /// Curve-fit tolerance of the default settings, mm, 0.001..=10.
    #[arg(long, value_name = "MM", default_value_t = bristle::pipeline::DEFAULT_TOLERANCE_MM)]
    pub tolerance: f64,
    #[command(flatten)]
    pub brush: BrushArgs,
    #[command(flatten)]
    pub driver: DriverArgs,
}

#[derive(Serialize)]
struct BenchReport<'a> {
    quick: bool,
    inputs: &'a [String],
    threads: usize,
    rows: &'a [Row],
    /// Hausdorff error the defaults may show against each accuracy knob's reference, mm.
    default_error_limit_mm: f64,
    /// Per knob, the default's worst error over the inputs.
    summary: &'a [KnobSummary],
    /// Whether every accuracy knob's default is under the limit on every input.
    defaults_under_limit: bool,
    /// Per input, how far the default run moves when every sample moves by up to 10 nm.
    noise_floor: &'a [NoiseFloor],
}

pub fn run(args: BenchArgs) -> Result<i32> {
    let defaults = Settings {
        brush: args.brush.params()?,
        driver: args.driver.settings()?,
        tolerance_mm: checked(args.tolerance, "tolerance", ranges::TOLERANCE_MM, "mm")?,
    };
    let mut inputs: Vec<String> = if args.inputs.is_empty() {
        DEFAULT_INPUTS.iter().map(|s| s.to_string()).collect()
    } else {
        args.inputs.clone()
    };
    if args.quick {
        // One short recording with real pressure (the perfect-freehand captures have none, so
        // few bristles touch): under two minutes in release mode.
        if args.inputs.is_empty() {
            inputs = vec![QUICK_INPUT.to_string()];
        }
        inputs.truncate(1);
    }
    let repeats = checked_count(
        args.repeats.unwrap_or(if args.quick { 1 } else { 3 }),
        "repeats",
        ranges::REPEATS,
    )?;
    let mut sweeps = knob_sweeps(&defaults, args.quick);
    if !args.knobs.is_empty() {
        for k in &args.knobs {
            if !Knob::ALL.iter().any(|knob| knob.name() == k) {
                return Err(BristleError::usage(format!("unknown knob {k:?} for --knobs")));
            }
        }
        sweeps.retain(|s| args.knobs.iter().any(|k| k == s.knob.name()));
    }

    // Every input read, and every setting's work estimated, before any of it is benched.
    let limits = if args.no_limits { ReadLimits::NONE } else { ReadLimits::DEFAULT };
    let mut recordings = Vec::new();
    for input in &inputs {
        let bytes = read_input_limited(input, limits.max_bytes)?;
        let recording = read_recording_with(&bytes, input, None, &limits)?;
        if !args.no_limits {
            check_sweeps_work(input, &recording, &defaults, &sweeps)?;
        }
        recordings.push(recording);
    }

    let mut rows = Vec::new();
    let mut noise = Vec::new();
    for (input, recording) in inputs.iter().zip(&recordings) {
        let mut default_run = DefaultRun::default();
        for sweep in &sweeps {
            let knob_rows =
                sweep_knob_with(input, recording, &defaults, sweep, repeats, &mut default_run)?;
            for row in &knob_rows {
                eprintln!("{}", table_line(row));
            }
            rows.extend(knob_rows);
        }
        let floor = noise_floor(input, recording, &defaults, &mut default_run)?;
        eprintln!("{}", noise_line(&floor));
        noise.push(floor);
    }

    std::fs::create_dir_all(&args.out).map_err(|e| {
        BristleError::usage(format!("cannot create output folder: {e}")).in_file(&args.out)
    })?;
    let dir = std::path::Path::new(&args.out);
    let path = |name: &str| dir.join(name).to_string_lossy().into_owned();
    write_atomic(&path("bench.csv"), csv(&rows).as_bytes())?;
    let summary = summarize(&rows);
    let defaults_under_limit = summary.iter().all(|k| k.under_limit != Some(false));
    let report = BenchReport {
        quick: args.quick,
        inputs: &inputs,
        threads: rayon::current_num_threads(),
        rows: &rows,
        default_error_limit_mm: DEFAULT_ERROR_LIMIT_MM,
        summary: &summary,
        defaults_under_limit,
        noise_floor: &noise,
    };
    write_json(&path("bench.json"), &report)?;
    write_atomic(&path("bench.svg"), plot_svg(&rows)?.as_bytes())?;
    print!("{}", table(&rows));
    for floor in &noise {
        println!("{}", noise_line(floor));
    }
    print!("{}", summary_text(&summary, defaults_under_limit));
    println!("wrote {}, {} and {}", path("bench.csv"), path("bench.json"), path("bench.svg"));
    Ok(0)
}

/// Refuses a bench whose sweeps would run a setting (the reference included) estimated past
/// the render limits on `recording`, naming the input, the knob and the setting.
fn check_sweeps_work(
    input: &str,
    recording: &Recording,
    defaults: &Settings,
    sweeps: &[KnobSweep],
) -> Result<()> {
    for sweep in sweeps {
        for &value in sweep.settings.iter().chain([&sweep.reference]) {
            // What `Settings::with` changes that the estimate sees: the step, the spacing and
            // the bristle count (vertices and the fit tolerance cost more work per step, not
            // more steps).
            let (mut brush, mut driver) = (defaults.brush.clone(), defaults.driver.clone());
            match sweep.knob {
                Knob::PhysicsStep => driver.physics_step_mm = value,
                Knob::StampSpacing => driver.stamp_spacing = value,
                Knob::Bristles => brush.bristles = value.round().clamp(1.0, 4096.0) as u32,
                Knob::Vertices | Knob::Tolerance => {}
            }
            let estimate = pipeline::estimate_work(recording, &Brush::build(&brush)?, &driver);
            let over = [
                ("bristle steps", estimate.bristle_steps, pipeline::MAX_BRISTLE_STEPS),
                ("contact poses", estimate.poses, pipeline::MAX_POSES),
            ]
            .into_iter()
            .find(|(_, n, limit)| n > limit);
            if let Some((what, n, limit)) = over {
                return Err(BristleError::input(format!(
                    "the bench's {} {value} run is estimated at {n} {what} (limit {limit}); \
                     bench fewer --bristles, leave the knob out with --knobs, or pass \
                     --no-limits",
                    sweep.knob.name()
                ))
                .in_file(input));
            }
        }
    }
    Ok(())
}

/// The default's verdict in a table line: within the limit, over it, or a look knob.
fn verdict(r: &Row) -> &'static str {
    match (r.accuracy_knob, r.is_default) {
        (false, _) => "look",
        (true, false) => "",
        (true, true) if r.within_limit() => "ok",
        (true, true) => "OVER",
    }
}

/// Per knob, the default's worst error over the inputs against the limit.
fn summary_text(summary: &[KnobSummary], all_under: bool) -> String {
    let mut out = format!(
        "default settings against each knob's reference (Hausdorff of the painted regions, limit \
         {DEFAULT_ERROR_LIMIT_MM} mm; boundary Hausdorff beside it):\n"
    );
    for k in summary {
        let verdict = match k.under_limit {
            Some(true) => "ok".to_string(),
            Some(false) => "OVER".to_string(),
            None => {
                "look knob (a different count places different bristles): not checked".to_string()
            }
        };
        let _ = writeln!(
            out,
            "  {:<16} {:>6}  worst {:>9.5} mm (boundary {:>8.5} mm; {}, {} inputs)  {verdict}",
            k.knob.name(),
            k.setting,
            k.worst_default_hausdorff_mm,
            k.worst_default_boundary_hausdorff_mm,
            short_name(&k.worst_input),
            k.inputs
        );
    }
    let _ = writeln!(
        out,
        "every accuracy knob's default under {DEFAULT_ERROR_LIMIT_MM} mm on every input: {}",
        if all_under { "yes" } else { "no" }
    );
    out
}

/// The noise floor of one input, as printed.
fn noise_line(f: &NoiseFloor) -> String {
    format!(
        "noise floor of {} (every sample moved by up to {} mm): region_h {:.5} mm, contact RMS \
         {:.5} mm, tip RMS {:.5} mm",
        short_name(&f.input),
        NOISE_MM,
        f.region_hausdorff_mm,
        f.contact_rms_mm,
        f.tip_rms_mm
    )
}

fn optional(v: Option<f64>, digits: usize) -> String {
    v.map(|v| format!("{v:.digits$}")).unwrap_or_else(|| "-".into())
}

fn table_line(r: &Row) -> String {
    format!(
        "{:<28} {:<16} {:>8} {:>9.4} {:>9.4} {:>10.5} {:>10.5} {:>10.5} {:>10} {:>10} {:>10} {:>6} {:>10} {:>5}",
        short_name(&r.input),
        r.knob.name(),
        format!("{}{}", r.setting, if r.is_default { "*" } else { "" }),
        r.wall_s,
        r.cpu_s,
        r.hausdorff_mm,
        r.region_hausdorff_mm,
        r.area_error_mm,
        optional(r.tip_rms_mm, 5),
        optional(r.contact_rms_mm, 5),
        optional(r.next_distance_mm, 5),
        optional(r.observed_order, 2),
        r.output_bytes,
        verdict(r)
    )
}

fn short_name(path: &str) -> String {
    std::path::Path::new(path)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.to_string())
}

/// The table printed to standard output (also pasted into BENCHMARKS.md).
fn table(rows: &[Row]) -> String {
    let mut out = format!(
        "{:<28} {:<16} {:>8} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>6} {:>10} {:>5}\n",
        "input",
        "knob",
        "setting",
        "wall_s",
        "cpu_s",
        "boundary_h",
        "region_h",
        "area_err",
        "tip_rms",
        "contact_rms",
        "next",
        "order",
        "bytes",
        "check"
    );
    for r in rows {
        out.push_str(&table_line(r));
        out.push('\n');
    }
    out.push_str(
        "(* = default; errors in mm against the knob's finest setting, on the exact unfitted \
         sweeps, except tolerance_mm: fitted against exact; boundary_h / region_h: Hausdorff \
         distance between the painted regions' boundaries / between the regions as point \
         sets; contact_rms: of the contact centres; next: distance to the run at the next finer \
         setting (contact RMS for physics_step_mm and vertices, region_h for the others, the \
         fit's own error for tolerance_mm); order: observed order of convergence from this and \
         the next two finer runs; check: region_h of the default against the limit; look: \
         bristles is not an accuracy knob)\n",
    );
    out
}

fn csv(rows: &[Row]) -> String {
    let mut out = String::from(
        "input,knob,accuracy_knob,setting,is_default,wall_s,cpu_s,hausdorff_mm,region_hausdorff_mm,\
         area_error_mm,tip_rms_mm,contact_rms_mm,next_distance_mm,observed_order,output_bytes,\
         curve_segments\n",
    );
    for r in rows {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{},{},{},{},{},{}",
            r.input,
            r.knob.name(),
            r.accuracy_knob,
            r.setting,
            r.is_default,
            r.wall_s,
            r.cpu_s,
            r.hausdorff_mm,
            r.region_hausdorff_mm,
            r.area_error_mm,
            r.tip_rms_mm.map(|v| format!("{v:.6}")).unwrap_or_default(),
            r.contact_rms_mm.map(|v| format!("{v:.6}")).unwrap_or_default(),
            r.next_distance_mm.map(|v| format!("{v:.6}")).unwrap_or_default(),
            r.observed_order.map(|v| format!("{v:.3}")).unwrap_or_default(),
            r.output_bytes,
            r.curve_segments
        );
    }
    out
}
