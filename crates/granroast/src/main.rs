//! `granroast`: runs a LIGGGHTS-style input script.
//!
//! ```text
//! granroast -in in.script [-var NAME VALUE...] [-log FILE|none] [-echo none|screen|log|both]
//!           [-screen none] [-threads N] [-simd auto|sse2|avx2|avx512]
//! granroast < in.script
//! ```
//!
//! Options are spelt as in LIGGGHTS (one dash); the two-dash forms work too.
//! Exit status: 0 on success; 1 on an input error or a failed write (to the screen,
//! the log file, a dump), with the message on stderr and in the log; 141 when the
//! reader of standard output went away (`granroast -in in.x | head`): the script
//! stops quietly there, as a program killed by `SIGPIPE` (see `output::log`).
//! Messages on stderr never panic: if stderr is closed too, only the status tells.

use clap::{ArgAction, CommandFactory, FromArgMatches, Parser};
use granroast_engine::output::Log;
use granroast_engine::script::variables::VarKind;
use granroast_engine::simd::Isa;
use granroast_engine::simulation::Echo;
use granroast_engine::{InputError, Simulation};
use std::io::{Read, Write};
use std::process::ExitCode;
use std::time::Instant;

mod huge_pages;

/// Command-line options.
#[derive(Parser, Debug)]
#[command(
    name = "granroast",
    version,
    about = "DEM engine for granular heat transfer and roasting; runs LIGGGHTS input scripts",
    after_help = "Options may be written with one dash as in LIGGGHTS: granroast -in in.script -var n 10"
)]
struct Cli {
    /// Input script (default: read from standard input).
    #[arg(long = "in", short = 'i', value_name = "FILE")]
    input: Option<String>,
    /// Define an index variable before the script runs: NAME VALUE... (an empty VALUE is allowed).
    #[arg(long = "var", short = 'v', num_args = 1.., value_names = ["NAME", "VALUE"], action = ArgAction::Append, allow_negative_numbers = true)]
    var: Vec<String>,
    /// Log file, or none.
    #[arg(
        long = "log",
        short = 'l',
        value_name = "FILE",
        default_value = "log.granroast"
    )]
    log: String,
    /// Echo the input lines: none, screen, log or both.
    #[arg(long = "echo", short = 'e', value_name = "WHERE", value_parser = ["none", "screen", "log", "both"])]
    echo: Option<String>,
    /// Screen output: none to silence it.
    #[arg(long = "screen", value_name = "none")]
    screen: Option<String>,
    /// Number of threads (default: all cores). Results do not depend on it.
    #[arg(long = "threads", value_name = "N", allow_negative_numbers = true)]
    threads: Option<i64>,
    /// Vector instructions of the inner loops: auto (AVX2 where the CPU has it), sse2, avx2 or avx512. Results do not depend on it.
    #[arg(long = "simd", value_name = "SET", value_parser = ["auto", "sse2", "avx2", "avx512"])]
    simd: Option<String>,
}

/// LIGGGHTS writes options with one dash; clap wants two for long names.
fn normalise(args: impl Iterator<Item = String>) -> Vec<String> {
    const LONG: &[&str] = &[
        "in", "var", "log", "echo", "screen", "threads", "simd", "help", "version",
    ];
    args.map(|a| match a.strip_prefix('-') {
        Some(rest) if !rest.starts_with('-') && LONG.contains(&rest) => format!("--{rest}"),
        Some("sc") => "--screen".to_string(),
        Some("h") => "--help".to_string(),
        _ => a,
    })
    .collect()
}

/// LIGGGHTS command-line options granroast does not have.
const LIGGGHTS_ONLY: &[&str] = &[
    "-cite",
    "-c",
    "-cuda",
    "-k",
    "-kokkos",
    "-nc",
    "-nocite",
    "-p",
    "-partition",
    "-pk",
    "-package",
    "-pl",
    "-plog",
    "-ps",
    "-pscreen",
    "-r",
    "-restart",
    "-ro",
    "-reorder",
    "-sf",
    "-suffix",
];

/// Print a command-line error as `ERROR: ...` and give the exit status 1
/// (help and version go to standard output with status 0).
fn cli_error(e: clap::Error, args: &[String]) -> ExitCode {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        return match e.print() {
            Ok(()) => ExitCode::SUCCESS,
            Err(w) if w.kind() == std::io::ErrorKind::BrokenPipe => {
                ExitCode::from(EXIT_SCREEN_CLOSED)
            }
            Err(w) => {
                report(&format!("ERROR: cannot write to standard output: {w}"));
                ExitCode::from(1)
            }
        };
    }
    let msg = match (e.kind(), e.get(ContextKind::InvalidArg)) {
        (ErrorKind::UnknownArgument, Some(ContextValue::String(bad))) => {
            // clap splits an unknown `-foo` into short flags: name the word as written
            let word = args
                .iter()
                .skip(1)
                .find(|a| *a == bad || (a.starts_with(bad.as_str()) && !a.starts_with("--")))
                .unwrap_or(bad);
            if word.starts_with('-') {
                format!("unknown option '{word}'")
            } else {
                format!("unexpected argument '{word}' (an input script is given as -in {word})")
            }
        }
        _ => {
            let text = e.render().to_string();
            let lines: Vec<&str> = text
                .lines()
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            lines.join(" ").trim_start_matches("error: ").to_string()
        }
    };
    report(&format!(
        "ERROR: {msg}\n  granroast takes -in FILE, -var NAME VALUE..., -log FILE|none, -echo none|screen|log|both, -screen none, -threads N, -simd auto|sse2|avx2|avx512, -h (granroast -h explains them)"
    ));
    ExitCode::from(1)
}

/// Most worker threads accepted, unless the machine has more cores.
const MAX_THREADS: usize = 256;

fn main() -> ExitCode {
    huge_pages::restart_with_huge_pages();
    let started = Instant::now();
    let args: Vec<String> = std::env::args().collect();
    if let Some(o) = args
        .iter()
        .skip(1)
        .find(|a| LIGGGHTS_ONLY.contains(&a.as_str()))
    {
        report(&format!(
            "ERROR: the LIGGGHTS command-line option {o} is not supported by granroast"
        ));
        return ExitCode::from(1);
    }
    let matches = match Cli::command().try_get_matches_from(normalise(args.iter().cloned())) {
        Ok(m) => m,
        Err(e) => return cli_error(e, &args),
    };
    let vars: Vec<Vec<String>> = matches
        .get_occurrences::<String>("var")
        .map(|occ| occ.map(|o| o.cloned().collect()).collect())
        .unwrap_or_default();
    let cli = match Cli::from_arg_matches(&matches) {
        Ok(c) => c,
        Err(e) => return cli_error(e, &args),
    };
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let max_threads = MAX_THREADS.max(cores);
    let asked = cli.threads.unwrap_or(cores as i64);
    let threads = match usize::try_from(asked) {
        Ok(n) if (1..=max_threads).contains(&n) => n,
        _ => {
            report(&format!(
                "ERROR: -threads must be between 1 and {max_threads} (this machine has {cores} core(s)), found {asked}"
            ));
            return ExitCode::from(1);
        }
    };
    if let Some(isa) = cli.simd.as_deref().and_then(Isa::from_name) {
        if let Err(e) = granroast_engine::simd::choose(isa) {
            report(&format!("ERROR: -simd {}: {e}", isa.name()));
            return ExitCode::from(1);
        }
    }
    let mut log = Log::screen_only();
    if cli.screen.as_deref() == Some("none") {
        log.screen = false;
    } else if let Some(s) = cli.screen.as_deref() {
        report(&format!(
            "ERROR: -screen takes 'none' (screen output to a file is not supported), found '{s}'"
        ));
        return ExitCode::from(1);
    }
    if cli.log != "none" {
        if let Err(e) = log.open_file(&cli.log, false) {
            report(&format!("ERROR: cannot open log file {}: {e}", cli.log));
            return ExitCode::from(1);
        }
    }
    let mut sim = Simulation::new(threads, log);
    sim.echo = match cli.echo.as_deref() {
        Some("none") => Echo::None,
        Some("screen") => Echo::Screen,
        Some("both") => Echo::Both,
        _ => Echo::Log,
    };
    sim.log.line(&format!(
        "granroast {} ({} thread(s), {})",
        env!("CARGO_PKG_VERSION"),
        threads,
        granroast_engine::simd::chosen().name()
    ));
    for v in &vars {
        let Some((name, values)) = v.split_first() else {
            continue;
        };
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            report(&format!(
                "ERROR: -var {name}: bad variable name: use letters, digits and _"
            ));
            return ExitCode::from(1);
        }
        let values = if values.is_empty() {
            vec![String::new()]
        } else {
            values.to_vec()
        };
        if let Err(msg) = sim
            .variables
            .define(name, VarKind::Index { values, pos: 0 })
        {
            report(&format!("ERROR: -var {name}: {msg}"));
            return ExitCode::from(1);
        }
    }
    let result = sim
        .log
        .check()
        .map_err(InputError::new)
        .and_then(|()| run_input(&mut sim, cli.input.as_deref()));
    finish(&mut sim, result, started)
}

/// Run the script `path`, or standard input without one.
fn run_input(sim: &mut Simulation, path: Option<&str>) -> Result<(), InputError> {
    match path {
        Some(path) => sim.run_file(path),
        None => {
            let mut bytes = Vec::new();
            match std::io::stdin().read_to_end(&mut bytes) {
                Ok(_) => sim.run_script_bytes("<stdin>", bytes),
                Err(e) => Err(InputError::new(format!("cannot read standard input: {e}"))),
            }
        }
    }
}

/// Exit status when the reader of standard output went away: what a shell shows for a
/// program killed by `SIGPIPE` (128 + 13), as for `yes | head -1`.
const EXIT_SCREEN_CLOSED: u8 = 141;

/// The end of the program: the wall time after a script that ran to its end, else the
/// error or the stop (see the module doc for the exit status).
fn finish(sim: &mut Simulation, result: Result<(), InputError>, started: Instant) -> ExitCode {
    let result = result.and_then(|()| {
        sim.log.line(&wall_time(started));
        sim.log.flush().map_err(InputError::new)
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if sim.log.stopped_by_closed_screen(&e) => stop_for_closed_screen(sim, &e),
        Err(e) => fail(sim, &e),
    }
}

/// `Total wall time: H:MM:SS` since `started`.
fn wall_time(started: Instant) -> String {
    let t = started.elapsed().as_secs();
    format!(
        "Total wall time: {}:{:02}:{:02}",
        t / 3600,
        t / 60 % 60,
        t % 60
    )
}

/// The reader of standard output went away (`granroast ... | head`): no error of the
/// run, so nothing goes to stderr; the log file says where the script stopped.
fn stop_for_closed_screen(sim: &mut Simulation, stop: &InputError) -> ExitCode {
    let at = stop
        .span
        .as_ref()
        .map(|s| format!(" at {}:{}", s.file, s.line))
        .unwrap_or_default();
    sim.log.log_only(&format!(
        "Stopped{at}: {}; the rest of the script was not run",
        stop.message
    ));
    match sim.log.flush() {
        // the log file failed while taking the note
        Err(msg) if !sim.log.screen_closed() => {
            report(&format!("ERROR: {msg}"));
            ExitCode::from(1)
        }
        _ => ExitCode::from(EXIT_SCREEN_CLOSED),
    }
}

/// Print the error on stderr and in the log; exit status 1.
fn fail(sim: &mut Simulation, e: &InputError) -> ExitCode {
    let text = e.to_string();
    report(&text);
    sim.log.log_only(&text);
    if let Err(msg) = sim.log.flush() {
        // the log file failed while taking the message (not the failure `e` reports)
        if !sim.log.screen_closed() && !e.message.ends_with(&msg) {
            report(&format!("ERROR: {msg}"));
        }
    }
    ExitCode::from(1)
}

/// Write a message and a newline to stderr. Unlike `eprintln!` this does not panic when
/// stderr is closed or full: there is nowhere left to say so, the exit status tells.
fn report(text: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}
