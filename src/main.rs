//! The `ahcsim` command line: parses arguments and calls the library.

use std::path::PathBuf;
use std::process::ExitCode;

use ahcsim::app::{self, RecordParams};
use ahcsim::input::SpectrumKind;
use clap::{Args, Parser, Subcommand, ValueEnum};

/// How a sweep or an escape study runs.
#[derive(Args)]
struct Batch {
    /// Output folder (default: the file's out, else runs/sweeps/<name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Run only the K-th of N deterministic slices, e.g. 2/8.
    #[arg(long)]
    shard: Option<ahcsim::study::sweep::Shard>,
    /// Skip runs already in the output folder's results.jsonl.
    #[arg(long)]
    resume: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
}

/// The most worker threads `--threads` takes.
const MAX_THREADS: usize = 1024;

impl Batch {
    /// Sets the thread count and loads the sweep file; returns it and its folder.
    fn start(
        &self,
        file: &std::path::Path,
    ) -> ahcsim::Result<(ahcsim::study::sweep::Sweep, PathBuf)> {
        if self.threads == Some(0) {
            return Err(ahcsim::InputErrors::single(
                file,
                "--threads",
                "must be at least 1 (leave it out to use every core)",
            )
            .into());
        }
        if let Some(n) = self.threads.filter(|&n| n > MAX_THREADS) {
            return Err(ahcsim::InputErrors::single(
                file,
                "--threads",
                format!(
                    "{n} is above {MAX_THREADS}; a run takes one thread, and threads beyond the \
                     cores ({}) only share them (leave it out to use every core)",
                    std::thread::available_parallelism().map_or(1, |c| c.get())
                ),
            )
            .into());
        }
        if let Some(n) = self.threads {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build_global()
                .map_err(|e| ahcsim::Error::Other(e.to_string()))?;
        }
        let sw = ahcsim::study::sweep::Sweep::load(file)?;
        let unused = sw.unused_output_fields();
        if !unused.is_empty() {
            let note = format!(
                "note: {}: {} of the base scene {} not used by a sweep: its runs write only \
                 results.jsonl and the tables (keep_series = \"parquet\" keeps each run's \
                 series); `ahcsim run` a run's scene for a recording or along-line results",
                file.display(),
                unused.join(", "),
                if unused.len() == 1 { "is" } else { "are" }
            );
            put(std::io::stderr().lock(), &format!("{note}\n"));
        }
        let dir = sw.out_dir(self.out.as_deref());
        Ok((sw, dir))
    }
}

/// Writes `text` to `w`, stopping quietly where it is closed (`ahcsim check … |
/// head`): a closed pipe is not an error of the command.
fn put(mut w: impl std::io::Write, text: &str) {
    let _ = w.write_all(text.as_bytes());
}

/// Text to stdout through [`put`].
fn say_raw(text: &str) {
    put(std::io::stdout().lock(), text);
}

/// `println!` through [`put`].
macro_rules! say {
    ($($t:tt)*) => {
        say_raw(&format!("{}\n", format_args!($($t)*)))
    };
}

/// `eprintln!` through [`put`].
macro_rules! warn {
    ($($t:tt)*) => {
        put(std::io::stderr().lock(), &format!("{}\n", format_args!($($t)*)))
    };
}

#[derive(Parser)]
#[command(
    name = "ahcsim",
    version,
    about = "Marine winch LARS with active heave compensation"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum SpectrumArg {
    Pm,
    Jonswap,
}

#[derive(Subcommand)]
enum Command {
    /// Validate scene files (and the records and tables they name) without running.
    Check {
        /// Scene files.
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
    },
    /// Run a scene and write its run folder (timeseries.csv, summary.json, summary.md).
    Run {
        /// Scene file.
        scene: PathBuf,
        /// Run folder (default: the scene's output.dir, else runs/<name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also write a rerun recording (.rrd) here (in place of output.record's run.rrd).
        #[arg(long)]
        record: Option<PathBuf>,
    },
    /// Run a parameter sweep: a base scene, axes and seeds (results.jsonl, summary.csv/.md).
    Sweep {
        /// Sweep file.
        sweep: PathBuf,
        #[command(flatten)]
        batch: Batch,
    },
    /// Monte-Carlo sheave-escape study: a sweep file whose base scene has [contact];
    /// escape probability per condition with Wilson 95 % intervals (escape_study.csv/.md).
    EscapeStudy {
        /// Study file (a sweep file, optionally with [stop]; shards only without it).
        study: PathBuf,
        #[command(flatten)]
        batch: Batch,
    },
    /// PNG plots: time histories of run folders (overlaid), the escape probability
    /// of an escape-study folder, or the tension extremes of a sweep folder.
    Plot {
        /// Run folders, or one escape-study or sweep folder (alone).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output PNG (default: time_histories.png, escape_probability.png or
        /// tension_extremes.png in the first folder).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Merge the output folders of a sweep's shards into one.
    Merge {
        /// Sweep file the shards ran.
        sweep: PathBuf,
        /// Shard output folders.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Merged output folder.
        #[arg(long)]
        out: PathBuf,
    },
    /// Open a recording in the rerun viewer (PyPI rerun-sdk of the same version).
    Replay {
        /// The .rrd file.
        recording: PathBuf,
    },
    /// Print the ship's RAO table for a scene as CSV.
    Rao {
        /// Scene file.
        scene: PathBuf,
    },
    /// Synthesize a wave elevation record (CSV) with its parameters beside it.
    SeaRecord {
        /// Output CSV path; parameters go to <stem>.meta.toml.
        #[arg(long)]
        out: PathBuf,
        /// Significant wave height (m).
        #[arg(long, visible_alias = "hs-m", allow_hyphen_values = true)]
        hs: f64,
        /// Wave spectrum: Pierson–Moskowitz (Eq 2) or DNV JONSWAP.
        #[arg(long, value_enum, default_value = "pm")]
        spectrum: SpectrumArg,
        /// Peak period (s): required with --spectrum jonswap, refused with pm.
        #[arg(long, visible_alias = "tp-s", allow_hyphen_values = true)]
        tp: Option<f64>,
        /// Seed of the random phases.
        #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
        seed: u64,
        /// Record length (s).
        #[arg(
            long,
            visible_alias = "duration-s",
            default_value_t = 600.0,
            allow_hyphen_values = true
        )]
        duration: f64,
        /// Sample interval (s).
        #[arg(
            long,
            visible_alias = "dt-s",
            default_value_t = 0.1,
            allow_hyphen_values = true
        )]
        dt: f64,
        /// Harmonic components summed (Eq 1, each a_i = √(2·S·Δω) by Eq 2).
        #[arg(long, default_value_t = 256, allow_hyphen_values = true)]
        components: usize,
        /// Lowest wave frequency (rad/s).
        #[arg(
            long,
            visible_alias = "omega-min-rad-s",
            default_value_t = 0.2,
            allow_hyphen_values = true
        )]
        omega_min: f64,
        /// Highest wave frequency (rad/s).
        #[arg(
            long,
            visible_alias = "omega-max-rad-s",
            default_value_t = 4.0,
            allow_hyphen_values = true
        )]
        omega_max: f64,
        /// Gravity (m/s²), for the spectrum's shape.
        #[arg(
            long,
            visible_alias = "gravity-m-s2",
            default_value_t = 9.8,
            allow_hyphen_values = true
        )]
        gravity: f64,
        /// Search this many seeds from --seed for the one closest to the target range.
        #[arg(long, requires_all = ["target_min", "target_max"], allow_hyphen_values = true)]
        search: Option<u64>,
        /// Target minimum elevation (m), e.g. -0.8.
        #[arg(
            long,
            visible_alias = "target-min-m",
            allow_hyphen_values = true,
            requires = "target_max"
        )]
        target_min: Option<f64>,
        /// Target maximum elevation (m), e.g. 0.7.
        #[arg(
            long,
            visible_alias = "target-max-m",
            allow_hyphen_values = true,
            requires = "target_min"
        )]
        target_max: Option<f64>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // Ctrl-C, SIGTERM (a job's time limit) or SIGHUP: finish the current step,
    // write what is there, exit 130.
    let _ = ctrlc::set_handler(|| {
        ahcsim::error::STOP.store(true, std::sync::atomic::Ordering::Relaxed)
    });
    let result: ahcsim::Result<()> = match cli.command {
        // Every file is checked and reported; the first error sets the exit code.
        Command::Check { scenes } => {
            let mut first: Option<ahcsim::Error> = None;
            for s in &scenes {
                match app::check_file(s) {
                    Ok(line) => say!("{}: {line}", s.display()),
                    Err(e) => {
                        warn!("{e}");
                        first.get_or_insert(e);
                    }
                }
            }
            // Each error is printed above, with its file.
            return match first {
                Some(e) => ExitCode::from(e.exit_code() as u8),
                None => ExitCode::SUCCESS,
            };
        }
        Command::Run { scene, out, record } => {
            app::run_with(&scene, out.as_deref(), record.as_deref(), true).map(|r| {
                say_raw(&ahcsim::observe::summary_markdown(&r.summary));
                say!("\nwrote {}", r.dir.display());
                if let Some(p) = &record {
                    say!("recorded {}", p.display());
                }
            })
        }
        Command::Replay { recording } => app::replay(&recording),
        Command::Sweep { sweep, batch } => (|| {
            let (sw, dir) = batch.start(&sweep)?;
            if sw.spec.stop.is_some() {
                warn!(
                    "note: {}: [stop] is read by `ahcsim escape-study` only; `ahcsim sweep` runs every seed",
                    sweep.display()
                );
            }
            let results = ahcsim::study::sweep::run(&sw, &dir, batch.shard, batch.resume, true)?;
            say!("{} runs in {}", results.len(), dir.display());
            let bad: Vec<_> = results.iter().filter(|r| r.status != "complete").collect();
            if let Some(first) = bad.first() {
                warn!(
                    "note: {} of {} runs did not complete ({}), first run {}: {}; each run's \
                     error is in {}",
                    bad.len(),
                    results.len(),
                    first.status,
                    first.run,
                    first.error.as_deref().unwrap_or("no error given"),
                    dir.join("results.jsonl").display()
                );
            }
            Ok(())
        })(),
        Command::EscapeStudy { study, batch } => (|| {
            let (sw, dir) = batch.start(&study)?;
            let seeds = sw.spec.seeds.len()
                + sw.spec
                    .axes
                    .iter()
                    .find(|a| a.field == "sea.seed")
                    .map_or(0, |a| a.values.len());
            if seeds < 2 {
                return Err(ahcsim::InputErrors::single(
                    &study,
                    "seeds",
                    "an escape probability needs trials: give at least two sea seeds",
                )
                .into());
            }
            if let Some(first) = sw.runs.first()
                && sw.scene(first)?.contact.is_none()
            {
                return Err(ahcsim::InputErrors::single(
                    &study,
                    "base",
                    "the base scene has no [contact] section: without the rope-sheave contact \
                     model no escape can happen; add [contact] or use `ahcsim sweep`",
                )
                .into());
            }
            let table = ahcsim::study::escape::run(&sw, &dir, batch.shard, batch.resume, true)?;
            for c in &table {
                let label: Vec<String> =
                    c.params.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                say!(
                    "{}: {}/{} escaped, p = {:.3} (95 % {:.3}–{:.3})",
                    if label.is_empty() {
                        "all".into()
                    } else {
                        label.join(", ")
                    },
                    c.escaped,
                    c.runs - c.failed,
                    c.probability,
                    c.interval.0,
                    c.interval.1
                );
            }
            say!("wrote {}", dir.join("escape_study.md").display());
            Ok(())
        })(),
        Command::Plot { dirs, out } => {
            app::plot(&dirs, out.as_deref()).map(|p| say!("wrote {}", p.display()))
        }
        Command::Merge { sweep, shards, out } => (|| {
            let sw = ahcsim::study::sweep::Sweep::load(&sweep)?;
            let results = ahcsim::study::sweep::merge(&sw, &shards, &out)?;
            say!("merged {} runs into {}", results.len(), out.display());
            Ok(())
        })(),
        Command::Rao { scene } => app::rao_csv(&scene).map(|s| say_raw(&s)),
        Command::SeaRecord {
            out,
            hs,
            spectrum,
            tp,
            seed,
            duration,
            dt,
            components,
            omega_min,
            omega_max,
            gravity,
            search,
            target_min,
            target_max,
        } => {
            let mut p = RecordParams {
                spectrum: match spectrum {
                    SpectrumArg::Pm => SpectrumKind::PiersonMoskowitz,
                    SpectrumArg::Jonswap => SpectrumKind::Jonswap,
                },
                hs_m: hs,
                tp_s: tp,
                gravity_m_s2: gravity,
                omega_min_rad_s: omega_min,
                omega_max_rad_s: omega_max,
                components,
                jitter: true,
                seed,
                duration_s: duration,
                dt_s: dt,
            };
            if let Err(e) = p.validate(&out) {
                warn!("{e}");
                return ExitCode::from(2);
            }
            let target = target_min.zip(target_max);
            let bad = |field: &str, m: &str| {
                warn!("{}", ahcsim::InputErrors::single(&out, field, m));
                ExitCode::from(2)
            };
            if let Some((lo, hi)) = target
                && !(lo < hi)
            {
                return bad(
                    "--target-min",
                    &format!("{lo} m is not below --target-max = {hi} m"),
                );
            }
            if search == Some(0) {
                return bad("--search", "must be at least 1 (the seeds to try)");
            }
            // The parameters file is TOML, whose integers are i64.
            let last = seed.checked_add(search.unwrap_or(1) - 1);
            if last.is_none_or(|l| i64::try_from(l).is_err()) {
                return bad(
                    "--seed",
                    &format!(
                        "{seed} (and the --search count after it) goes above 2^63 − 1, the \
                         largest seed the parameters file (TOML) can hold"
                    ),
                );
            }
            (|| {
                // Where it goes is checked before the search (which may be long).
                app::check_record_out(&out)?;
                if let (Some(n), Some(t)) = (search, target) {
                    p.seed = app::search_seed(&p, t, seed, n)?.0;
                }
                app::write_record(&p, &out, target).map(|(lo, hi)| {
                    say!(
                        "wrote {} (seed {}, elevation {lo:.3} to {hi:.3} m)",
                        out.display(),
                        p.seed
                    )
                })
            })()
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            warn!("{e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
