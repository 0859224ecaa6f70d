//! The `bristle` command line: a thin layer over the library that reads and writes files.
//!
//! Each subcommand lives in `src/cli/<name>.rs` with its clap `Args`; shared I/O helpers
//! (reading inputs, atomic writes, `--stats`) are in `src/cli/io.rs`.

mod cli;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "bristle",
    version,
    about = "Natural-media bristle-brush strokes from stylus recordings"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the strokes, samples, bounds and channels found in recordings.
    Inspect(cli::inspect::InspectArgs),
    /// Run one bristle rod scenario (JSON, SI units) and print the result as JSON.
    Rod(cli::rod::RodArgs),
    /// List the brush presets (or save one as JSON).
    Brushes(cli::brushes::BrushesArgs),
    /// Render recordings to SVG, PDF or PNG (or write contact poses with --poses).
    Render(Box<cli::render::RenderArgs>),
    /// Measure run time against error for every speed/accuracy knob.
    Bench(Box<cli::bench::BenchArgs>),
}

/// Parses the command line; a mistake in it is one line `bristle: ...` and exit 2, like every
/// other error (clap's own report spans several lines: its tip joins the line, its usage
/// reminder is dropped). Help and version print as clap writes them.
fn parse_cli() -> Cli {
    use clap::error::ErrorKind;
    match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => match e.kind() {
            ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => e.exit(),
            _ => {
                let text = e.render().to_string();
                let mut line = String::new();
                let parts = text.lines().map(str::trim).filter(|l| {
                    !l.is_empty() && !l.starts_with("Usage:") && !l.starts_with("For more")
                });
                for part in parts {
                    if !line.is_empty() {
                        line.push_str(if line.ends_with(':') { " " } else { "; " });
                    }
                    line.push_str(part.strip_prefix("error: ").unwrap_or(part));
                }
                eprintln!("bristle: {line} (see --help)");
                std::process::exit(2);
            }
        },
    }
}

/// Threads `RAYON_NUM_THREADS` may ask for: 0 (one per core) up to 256, or the machine's core
/// count where that is more. Thousands of threads on a few cores only spin: 5000 made a
/// one-sample render take 18 s instead of 0.06 s.
fn check_thread_count() -> bristle::error::Result<()> {
    let Some(value) = std::env::var_os("RAYON_NUM_THREADS") else { return Ok(()) };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let most = cores.max(256);
    let text = value.to_string_lossy();
    match text.trim().parse::<usize>() {
        Ok(n) if n <= most => Ok(()),
        _ => Err(bristle::error::BristleError::usage(format!(
            "RAYON_NUM_THREADS {}",
            bristle::error::out_of_range(text.as_ref(), ("0", &most.to_string()), "threads")
        ))),
    }
}

fn main() {
    let cli = parse_cli();
    // From here on SIGINT and SIGTERM remove every temporary file before exiting.
    if let Err(err) = check_thread_count().and_then(|_| cli::interrupt::install()) {
        eprintln!("bristle: {err}");
        std::process::exit(err.exit_code());
    }
    let result = match cli.command {
        Command::Inspect(args) => cli::inspect::run(args),
        Command::Rod(args) => cli::rod::run(args),
        Command::Brushes(args) => cli::brushes::run(args),
        Command::Render(args) => cli::render::run(*args),
        Command::Bench(args) => cli::bench::run(*args),
    };
    match result {
        Ok(code) => std::process::exit(code),
        Err(err) => {
            eprintln!("bristle: {err}");
            std::process::exit(err.exit_code());
        }
    }
}
