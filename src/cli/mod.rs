//! Command-line front end: argument parsing, exit codes, error printing.
//!
//! Exit codes: 0 success (a closed output pipe counts as success), 2 bad input
//! or usage, 1 any other failure.

/// `println!` that returns the write's result (see [`out`]).
macro_rules! outln {
    () => {
        $crate::cli::out::write_out(format_args!("\n"))
    };
    ($($t:tt)*) => {
        $crate::cli::out::write_out(format_args!("{}\n", format_args!($($t)*)))
    };
}

/// `print!` that returns the write's result (see [`out`]).
macro_rules! out {
    ($($t:tt)*) => {
        $crate::cli::out::write_out(format_args!($($t)*))
    };
}

/// `eprintln!` that never panics (see [`out`]).
macro_rules! errln {
    ($($t:tt)*) => {
        $crate::cli::out::write_err(format_args!("{}\n", format_args!($($t)*)))
    };
}

pub mod out;

// The `bench` subcommands print the headline figures; their code lives
// with the criterion benches in benches/headline/ (one place for benches),
// and is compiled into the binary here.
#[path = "../../benches/headline/bench.rs"]
pub mod bench;
#[path = "../../benches/headline/bench_detect.rs"]
pub mod bench_detect;
#[path = "../../benches/headline/bench_fit.rs"]
pub mod bench_fit;
#[path = "../../benches/headline/bench_lens.rs"]
pub mod bench_lens;
#[path = "../../benches/headline/bench_predict.rs"]
pub mod bench_predict;
#[path = "../../benches/headline/bench_process.rs"]
pub mod bench_process;
#[path = "../../benches/headline/bench_sim.rs"]
pub mod bench_sim;
#[path = "../../benches/headline/bench_sync.rs"]
pub mod bench_sync;
#[path = "../../benches/headline/bench_video.rs"]
pub mod bench_video;
pub mod calibrate;
pub mod calibration;
pub mod compare;
pub mod demo;
pub mod detect_grid;
pub mod detect_object;
pub mod exit;
pub mod export;
pub mod fit;
pub mod fit_inputs;
pub mod fit_output;
pub mod format;
pub mod hang;
pub mod import;
pub mod model_args;
pub mod pixel_args;
pub mod predictive_args;
pub mod process;
pub mod progress;
pub mod report;
pub mod scale;
pub mod simulate;
pub mod synth;
pub mod track;
pub mod validate_stereo;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Stereo photogrammetry and trajectory simulation of debris in laboratory
/// tornado simulators (after Crawford 2012, Iowa State University).
///
/// Typical session: `calibrate` each camera's grid-dot file, `track` the two
/// pixel logs into a 3D track in the vortex frame, `validate-stereo` a
/// hanging-object track against hand measurements. `synth` makes scenes with
/// known truth; `demo` runs the whole chain on the bundled samples.
/// `import dltdv8|argus` reads other digitising tools' 2D points into pixel
/// logs, `export dltdv8` writes tracks and logs in DLTdv8's layout;
/// `calibration list|export` shows the calibration files built in.
#[derive(Debug, Parser)]
#[command(name = "debristrack", version, about, long_about, max_term_width = 100)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    Demo(demo::Args),
    Calibrate(calibrate::Args),
    Calibration(calibration::Args),
    Track(track::Args),
    DetectGrid(detect_grid::Args),
    DetectObject(detect_object::ObjectArgs),
    DetectSync(detect_object::SyncArgs),
    ValidateStereo(validate_stereo::Args),
    Synth(synth::Args),
    Simulate(simulate::Args),
    Compare(compare::Args),
    Hang(hang::Args),
    Fit(fit::Args),
    Report(report::Args),
    Import(import::Args),
    Export(export::Args),
    Process(process::Args),
    Scale(scale::ScaleArgs),
    Swirl(scale::SwirlArgs),
    Bench(bench::Args),
}

/// Print clap's help, version or usage error and say the exit code: 2 for
/// a usage error; for --help and --version 0, or 1 when standard output
/// cannot take them (`> /dev/full`; a closed pipe is still success).
fn print_parse_outcome(e: &clap::Error) -> u8 {
    use std::io::Write;
    if e.use_stderr() {
        let _ = e.print();
        return 2;
    }
    let written = e.print().and_then(|()| std::io::stdout().flush());
    match written {
        Ok(()) => 0,
        Err(w) if w.kind() == std::io::ErrorKind::BrokenPipe => 0,
        Err(w) => {
            errln!("error: cannot write to standard output: {w}");
            1
        }
    }
}

/// Parse, run, and map the outcome to an exit code.
pub fn main() -> ExitCode {
    // A run stopped by SIGINT/SIGTERM removes its unfinished outputs; without
    // signals (an unusual platform) temporaries still go on every other exit.
    let _ = debristrack::io::cleanup::install_signal_cleanup();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => return ExitCode::from(print_parse_outcome(&e)),
    };
    let result = match cli.command {
        Command::Demo(a) => demo::run(a),
        Command::Fit(a) => fit::run(a),
        Command::Calibrate(a) => calibrate::run(a),
        Command::Calibration(a) => calibration::run(a),
        Command::Track(a) => track::run(a),
        Command::DetectGrid(a) => detect_grid::run(a),
        Command::DetectObject(a) => detect_object::run_object(a),
        Command::DetectSync(a) => detect_object::run_sync(a),
        Command::ValidateStereo(a) => validate_stereo::run(a),
        Command::Synth(a) => synth::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Hang(a) => hang::run(a),
        Command::Report(a) => report::run(a),
        Command::Import(a) => import::run(a),
        Command::Export(a) => export::run(a),
        Command::Process(a) => process::run(a),
        Command::Scale(a) => scale::run_scale(a),
        Command::Swirl(a) => scale::run_swirl(a),
        Command::Bench(a) => bench::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let code = exit::code_for(&e);
            if code != 0 {
                errln!("error: {}", e);
            }
            ExitCode::from(code)
        }
    }
}
