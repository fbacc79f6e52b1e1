//! The `hugoniot` command line. `main` only calls `run`, so the CLI is testable.
//!
//! Exit codes: 0 success, 1 usage error, 2 bad input (scenario, material, arguments),
//! 3 the run became unstable, 4 an output could not be written, 5 a validation check failed.

#![allow(clippy::result_large_err)]

pub mod bench;
mod examples;
pub mod plots;
pub mod validate;

use clap::{Parser, Subcommand};
use hugoniot::run::{Progress, RunOptions, RunSummary};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::collections::BTreeMap;
use std::ffi::OsString;
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "hugoniot",
    version,
    about = "SPH hydrocode for high-velocity impact and shock waves"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scenario file and write its outputs.
    Run {
        /// The scenario (TOML, see docs/scenario.md or `hugoniot example`).
        scenario: PathBuf,
        /// Output directory (overrides `output.directory`).
        #[arg(long, short)]
        output: Option<PathBuf>,
        /// Worker threads (default: all cores). Any count gives the same bits.
        #[arg(long, short = 'j')]
        threads: Option<usize>,
        /// No progress bar and no summary.
        #[arg(long, short)]
        quiet: bool,
        /// Continue from the newest valid checkpoint in OUTPUT/checkpoint (the finished
        /// outputs are bitwise identical to an uninterrupted run's).
        #[arg(long)]
        resume: bool,
        /// Overwrite an output directory that holds another scenario's run.
        #[arg(long)]
        force: bool,
        /// Wall-clock seconds between checkpoints, besides the one at every snapshot.
        #[arg(long, value_name = "SECONDS", default_value_t = 600.0)]
        checkpoint_every: f64,
    },
    /// Print a shipped example scenario (without NAME: list them).
    Example { name: Option<String> },
    /// Run the validation cases (docs/validation.md V1-V5; V6 with --case V6 or --full) and
    /// print one table against the analytic references (seed results beside them); exit
    /// code 5 when a case fails.
    Validate {
        /// The paper's resolution for every case (default: reduced where that still
        /// proves the point).
        #[arg(long)]
        full: bool,
        /// Only this case (V1, V2, V3, V4, V5).
        #[arg(long)]
        case: Option<String>,
        /// Where the runs, validation.md and the plots go.
        #[arg(long, short, default_value = "out/validation")]
        output: PathBuf,
        /// The pair passes' arithmetic: `double` (the cases as shipped) or `mixed` (every
        /// case with `[sph] precision = "mixed"`, judged with the same tolerances).
        #[arg(long, default_value = "double", value_parser = ["double", "mixed"])]
        precision: String,
    },
    /// Speed of the fixed bench cases (plate-1d, plate-2d, impact-3d): particle-steps/s,
    /// pair interactions/s, memory per particle and the share of each stage of the step.
    Bench {
        /// Worker threads (default: each case with 1 thread and with all cores, side by
        /// side).
        #[arg(long, short = 'j')]
        threads: Option<usize>,
        /// Only this case (plate-1d, plate-2d, impact-3d; default: all three).
        #[arg(long)]
        case: Option<String>,
        /// Also write the figures as JSON to this file.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Run every case (on each thread count) this many times and report the fastest
        /// run, with the spread of all: on a shared or virtual machine a single run can be
        /// slowed by the neighbours, never sped up. The repetitions alternate the thread
        /// counts, so each sees the machine at about the same time.
        #[arg(long, default_value_t = 1)]
        repeat: usize,
        /// Run this many steps of every case instead of its own length (for tests).
        #[arg(long, hide = true)]
        steps: Option<u64>,
        /// The pair passes' arithmetic: `double` (the cases as shipped) or `mixed` (the
        /// cases with `[sph] precision = "mixed"`: the pair arithmetic in single precision).
        #[arg(long, default_value = "double", value_parser = ["double", "mixed"])]
        precision: String,
        /// Only probe the clock of every core at once (a chain of dependent additions, one
        /// a cycle), print it in GHz and exit: to tell, beside another code's run, which
        /// clock the machine gave it (bench/peers/run.sh does this before every timed run).
        #[arg(long, conflicts_with_all = ["case", "json", "steps", "repeat"])]
        clock_only: bool,
    },
    /// List the built-in materials with their constants and sources.
    Materials,
    /// Impedance-match state of a flyer hitting a target (from the library's Hugoniots);
    /// with --rigid-wall, Wilbeck's bird-strike references for the flyer on a rigid wall.
    Shock {
        /// Flyer material (a library name, see `hugoniot materials`); with --rigid-wall, the
        /// projectile.
        #[arg(long, required_unless_present = "rigid_wall")]
        flyer: Option<String>,
        /// Target material (not with --rigid-wall).
        #[arg(long, required_unless_present = "rigid_wall")]
        target: Option<String>,
        /// Impact velocity, m/s (with --rigid-wall: its component normal to the wall).
        #[arg(long)]
        velocity: f64,
        /// The flyer hits a rigid wall (Wilbeck's theory, seed 003): Hugoniot and steady
        /// pressures, release speed, critical tilt angle, elastic energy.
        #[arg(long)]
        rigid_wall: bool,
        /// Projectile radius (or half-width) a, m: shock duration, radial steady pressure,
        /// elastic energy of a flat cylinder (with --rigid-wall).
        #[arg(long, requires = "rigid_wall")]
        radius: Option<f64>,
        /// Projectile length L, m: the steady-pressure window [T/3, 2T/3], T = L/v (with
        /// --rigid-wall).
        #[arg(long, requires = "rigid_wall")]
        length: Option<f64>,
    },
}

/// Parse the arguments and run the command; returns the process exit code.
pub fn run(args: Vec<OsString>) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 1 } else { 0 };
        }
    };
    match cli.command {
        Command::Run {
            scenario,
            output,
            threads,
            quiet,
            resume,
            force,
            checkpoint_every,
        } => {
            if checkpoint_every.is_nan() || checkpoint_every <= 0.0 {
                eprintln!("error: --checkpoint-every must be a positive number of seconds, got {checkpoint_every}");
                return 2;
            }
            let opts = RunOptions {
                output,
                resume,
                force,
                checkpoint_every: Some(checkpoint_every),
                interrupt: Some(install_signal_handlers()),
                stop_after_steps: None,
            };
            cmd_run(&scenario, opts, threads, quiet)
        }
        Command::Example { name } => cmd_example(name.as_deref()),
        Command::Validate {
            full,
            case,
            output,
            precision,
        } => {
            let set = validate::Settings {
                full,
                mixed: precision == "mixed",
            };
            cmd_validate(set, case.as_deref(), &output)
        }
        Command::Bench {
            threads,
            case,
            json,
            repeat,
            steps,
            precision,
            clock_only,
        } => {
            let mixed = precision == "mixed";
            if clock_only {
                cmd_clock(threads)
            } else {
                cmd_bench(
                    threads,
                    case.as_deref(),
                    json.as_deref(),
                    repeat,
                    steps,
                    mixed,
                )
            }
        }
        Command::Materials => {
            print!(
                "{}",
                hugoniot::analytic::format_material_table(&hugoniot::material::library::all())
            );
            0
        }
        Command::Shock {
            flyer,
            target,
            velocity,
            rigid_wall: true,
            radius,
            length,
        } => {
            if target.is_some() {
                // Not clap's conflicts_with: that would let --radius through without --rigid-wall.
                eprintln!("error: --target is not used with --rigid-wall (the wall is the target)");
                return 2;
            }
            cmd_rigid_wall(flyer.as_deref(), velocity, radius, length)
        }
        // Without --rigid-wall clap requires both --flyer and --target.
        Command::Shock {
            flyer,
            target,
            velocity,
            ..
        } => cmd_shock(
            flyer.as_deref().unwrap_or_default(),
            target.as_deref().unwrap_or_default(),
            velocity,
        ),
    }
}

fn cmd_validate(set: validate::Settings, case: Option<&str>, out: &std::path::Path) -> i32 {
    let rows = match validate::validate(set, case, out) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e:#}");
            return 2;
        }
    };
    let table = validate::table(&rows);
    print!("{table}");
    let failed = rows.iter().filter(|r| r.passed() == Some(false)).count();
    let judged = rows.iter().filter(|r| r.passed().is_some()).count();
    let mut md = format!(
        "# Hugoniot validation ({}{})\n\nAnalytic references are judged; seed results (another code's numbers) are shown beside them and never judged.\n\n{table}\n{} of {judged} checks passed.\n",
        if set.full { "paper resolution" } else { "default resolution" },
        if set.mixed {
            ", every case with [sph] precision = \"mixed\""
        } else {
            ""
        },
        judged - failed
    );
    md += &validate::plots_section(out, &rows);
    if let Err(e) = hugoniot::output::write_atomic(&out.join("validation.md"), md.as_bytes()) {
        eprintln!("error: {e}");
        return 4;
    }
    println!(
        "{} of {judged} checks passed; table and plots in {}",
        judged - failed,
        out.join("validation.md").display()
    );
    if failed > 0 {
        5
    } else {
        0
    }
}

/// A pool of `threads` workers (default: one per core), or the exit code after saying why
/// not: 2 for `--threads 0`, 4 when the threads cannot be started.
fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, i32> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            eprintln!("error: --threads must be at least 1");
            return Err(2);
        }
        builder = builder.num_threads(n);
    }
    builder.build().map_err(|e| {
        match threads {
            Some(n) => eprintln!("error: cannot start {n} threads: {e}"),
            None => eprintln!("error: cannot start the worker threads: {e}"),
        }
        4
    })
}

/// `bench --clock-only`: the clock probe on `threads` workers (default: every core) at
/// once, one figure per worker, slowest first.
fn cmd_clock(threads: Option<usize>) -> i32 {
    let pool = match thread_pool(threads) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let mut ghz: Vec<f64> = pool
        .broadcast(|_| bench::clock_probe())
        .into_iter()
        .flatten()
        .collect();
    if ghz.is_empty() {
        eprintln!("error: the clock probe runs on x86-64 only");
        return 2;
    }
    ghz.sort_by(f64::total_cmp);
    let list: Vec<String> = ghz.iter().map(|g| format!("{g:.3}")).collect();
    let nominal =
        bench::nominal_mhz().map_or(String::new(), |n| format!(" (nominal {:.3})", n / 1e3));
    println!("clock probe: {} GHz{nominal}", list.join(" "));
    0
}

fn cmd_bench(
    threads: Option<usize>,
    case: Option<&str>,
    json: Option<&std::path::Path>,
    repeat: usize,
    steps: Option<u64>,
    mixed: bool,
) -> i32 {
    let cases: Vec<&str> = match case {
        Some(c) => match bench::check_case(c) {
            Ok(c) => vec![c],
            Err(e) => {
                eprintln!("error: {e}");
                return e.exit_code();
            }
        },
        None => bench::CASES.iter().map(|(n, _)| *n).collect(),
    };
    if threads == Some(0) {
        eprintln!("error: --threads must be at least 1");
        return 2;
    }
    if steps == Some(0) {
        eprintln!("error: --steps must be at least 1");
        return 2;
    }
    if repeat == 0 {
        eprintln!("error: --repeat must be at least 1");
        return 2;
    }
    let all = rayon::ThreadPoolBuilder::new()
        .build()
        .map(|p| p.current_num_threads())
        .unwrap_or(1);
    let counts: Vec<usize> = match threads {
        Some(n) => vec![n],
        None if all > 1 => vec![1, all],
        None => vec![1],
    };
    print!("{}", bench::machine_line(all));
    if mixed {
        println!("precision: mixed (every case with [sph] precision = \"mixed\": the pair arithmetic in f32)");
    }
    print!("{}", bench::header());
    let mut runs = Vec::new();
    for c in cases {
        // every[k]: the runs on counts[k], one per repetition.
        let mut every: Vec<Vec<bench::Measurement>> = vec![Vec::new(); counts.len()];
        for rep in 0..repeat {
            for (k, &t) in counts.iter().enumerate() {
                eprintln!(
                    "bench: {c} on {t} thread{}{} ...",
                    if t == 1 { "" } else { "s" },
                    if repeat > 1 {
                        format!(", run {} of {repeat}", rep + 1)
                    } else {
                        String::new()
                    }
                );
                match bench::measure(c, t, steps, mixed) {
                    Ok(m) => every[k].push(m),
                    Err(e) => {
                        eprintln!("error: bench {c}: {e}");
                        return e.exit_code();
                    }
                }
            }
        }
        let mut base: Option<bench::Measurement> = None;
        for (runs_t, &t) in every.into_iter().zip(&counts) {
            let m = bench::fastest(runs_t);
            print!("{}", bench::row(&m, base.as_ref()));
            if let Some(b) = base.as_ref().filter(|_| t > 1) {
                print!("{}", bench::stage_row(&m, b));
            }
            if base.is_none() && t == 1 {
                base = Some(m.clone());
            }
            runs.push(m);
        }
    }
    println!(
        "stages (% of the timed step): nbr neighbour search (with ghosts), p1 pass 1 \
         (kinematics),\n  cons constitutive update (EOS, strength, failure), p2 pass 2 \
         (momentum, energy, artificial stress, walls),\n  int integration (kick, drift, dt), \
         out output"
    );
    println!(
        "B/part: the process's peak resident set (VmHWM, reset before each run where Linux \
         allows) over the particles"
    );
    println!(
        "clock: the slowest worker's clock probe just before the run (dependent additions, \
         one a cycle): a run\n  at a lower clock is slower for that reason; one slower at \
         the same clock was slowed by\n  something the probe does not see (a neighbour on \
         the core's other hyperthread, in the cache)"
    );
    if let Some(path) = json {
        let doc = bench::json(&runs, all);
        if let Err(e) = hugoniot::output::write_json_atomic(path, &doc) {
            eprintln!("error: {}: {e}", path.display());
            return 4;
        }
    }
    0
}

fn cmd_example(name: Option<&str>) -> i32 {
    match name {
        None => {
            println!("Shipped examples (print one with `hugoniot example NAME > NAME.toml`):");
            for (n, text) in examples::ALL {
                let title = text
                    .lines()
                    .find_map(|l| l.strip_prefix("title = "))
                    .unwrap_or("")
                    .trim_matches('"');
                println!("  {n:<24} {title}");
            }
            0
        }
        Some(n) => match examples::ALL.iter().find(|(k, _)| *k == n) {
            Some((_, text)) => {
                print!("{text}");
                0
            }
            None => {
                let names: Vec<&str> = examples::ALL.iter().map(|(k, _)| *k).collect();
                eprintln!(
                    "error: no example named `{n}`; the examples are: {}",
                    names.join(", ")
                );
                2
            }
        },
    }
}

fn cmd_shock(flyer: &str, target: &str, velocity: f64) -> i32 {
    use hugoniot::analytic;
    let get = |name: &str, role: &str| -> Result<hugoniot::material::Material, String> {
        hugoniot::material::library::lookup(name).ok_or_else(|| {
            format!("error: --{role}: no library material named `{name}` (`hugoniot materials` lists them)")
        })
    };
    let (f, t) = match (get(flyer, "flyer"), get(target, "target")) {
        (Ok(f), Ok(t)) => (f, t),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("{e}");
            return 2;
        }
    };
    if !(velocity.is_finite() && velocity > 0.0) {
        eprintln!("error: --velocity must be a positive number of m/s, not {velocity}");
        return 2;
    }
    let (Some(hf), Some(ht)) = (
        analytic::hugoniot::LinearHugoniot::from_material(&f),
        analytic::hugoniot::LinearHugoniot::from_material(&t),
    ) else {
        eprintln!(
            "error: `hugoniot shock` needs materials with a Mie-Gruneisen (linear Us-up) Hugoniot"
        );
        return 2;
    };
    let m = analytic::impedance::impedance_match(&hf, &ht, velocity);
    print!("{}", analytic::format_shock_report(flyer, target, &m));
    // With strength (elastic or elastic-perfectly-plastic library entries): the uniaxial-
    // strain Hugoniots, the HEL and the two-wave state, beside the hydrodynamic one.
    use analytic::elastic_plastic::{
        format_elastic_plastic_report, impedance_match_elastic_plastic, ElasticPlastic,
    };
    if let (Some(ef), Some(et)) = (
        ElasticPlastic::from_material(&f),
        ElasticPlastic::from_material(&t),
    ) {
        let em = impedance_match_elastic_plastic(&ef, &et, velocity);
        println!();
        println!(
            "With strength (uniaxial strain): interface particle velocity {:.4} m/s, sigma_xx {:.6} GPa",
            em.interface_velocity,
            em.sigma_xx / 1e9
        );
        print!("{}", format_elastic_plastic_report(target, &et, &em.target));
    }
    0
}

/// `hugoniot shock --rigid-wall`: Wilbeck's bird-strike references for the projectile
/// `flyer` hitting a rigid wall at the normal speed `velocity` (seed 003; docs/validation.md V5).
fn cmd_rigid_wall(
    flyer: Option<&str>,
    velocity: f64,
    radius: Option<f64>,
    length: Option<f64>,
) -> i32 {
    use hugoniot::analytic::{format_wilbeck_report, LinearHugoniot, WilbeckImpact};
    let Some(name) = flyer else {
        eprintln!(
            "error: --rigid-wall needs --flyer NAME, the projectile material \
             (`hugoniot materials` lists them)"
        );
        return 2;
    };
    let Some(m) = hugoniot::material::library::lookup(name) else {
        eprintln!(
            "error: --flyer: no library material named `{name}` (`hugoniot materials` lists them)"
        );
        return 2;
    };
    if !(velocity.is_finite() && velocity > 0.0) {
        eprintln!("error: --velocity must be a positive number of m/s, not {velocity}");
        return 2;
    }
    for (flag, value) in [("--radius", radius), ("--length", length)] {
        if let Some(x) = value.filter(|x| !(x.is_finite() && *x > 0.0)) {
            eprintln!("error: {flag} must be a positive number of m, not {x}");
            return 2;
        }
    }
    let Some(h) = LinearHugoniot::from_material(&m) else {
        eprintln!(
            "error: `hugoniot shock --rigid-wall` needs a Mie-Gruneisen (linear Us-up) \
             projectile; `{name}` has a {} EOS",
            m.eos.model_name()
        );
        return 2;
    };
    print!(
        "{}",
        format_wilbeck_report(name, &WilbeckImpact::new(&h, velocity), radius, length)
    );
    if let hugoniot::eos::Eos::MieGruneisen(hugoniot::eos::MieGruneisen { gamma0, a, .. }) = m.eos {
        if gamma0 != 0.0 || a != 0.0 {
            println!(
                "\nnote: `{name}` has gamma0 = {gamma0}, a = {a}; the release speed and the elastic \
                 energy above follow the Hugoniot curve p(eta) = rho0 c0^2 eta/(1 - s eta)^2 \
                 (gamma0 = 0 in Wilbeck's theory), not the isentrope of this EOS; p_H and Us \
                 do not depend on gamma0."
            );
        }
    }
    0
}

/// SIGINT and SIGTERM set the returned flag to the signal's number: the run writes a
/// checkpoint at the end of the step and exits. A second SIGINT (or SIGTERM) while the
/// flag is set exits at once, with code 130 (143).
fn install_signal_handlers() -> std::sync::Arc<std::sync::atomic::AtomicI32> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
    use std::sync::Arc;
    let flag = Arc::new(AtomicI32::new(0));
    let armed = Arc::new(AtomicBool::new(false));
    for sig in [SIGINT, SIGTERM] {
        // Registered first, so it sees `armed` as the earlier signal left it.
        let _ = signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, armed.clone());
        let f = flag.clone();
        let a = armed.clone();
        // SAFETY: the action only stores to atomics, which is async-signal-safe.
        let _ = unsafe {
            signal_hook::low_level::register(sig, move || {
                f.store(sig, Ordering::SeqCst);
                a.store(true, Ordering::SeqCst);
            })
        };
    }
    flag
}

fn cmd_run(path: &std::path::Path, opts: RunOptions, threads: Option<usize>, quiet: bool) -> i32 {
    let loaded = match hugoniot::scenario::load(path) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    let pool = match thread_pool(threads) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let show = !quiet && std::io::stderr().is_terminal();
    let bar = ProgressBar::with_draw_target(
        Some(1000),
        if show {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    bar.set_style(
        ProgressStyle::with_template("{bar:30.cyan/blue} {percent:>3}% {msg} ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut last_draw = 0.0;
    let mut on_progress = |p: &Progress| {
        if !show || (p.wall_seconds - last_draw < 0.1 && p.time < p.end) {
            return;
        }
        last_draw = p.wall_seconds;
        let pss = if p.wall_seconds > 0.0 {
            p.particles as f64 * p.step as f64 / p.wall_seconds
        } else {
            0.0
        };
        bar.set_position((1000.0 * p.time / p.end) as u64);
        bar.set_message(format!(
            "t = {:.4} us, step {}, dt = {:.3e} s, {:.3e} particle-steps/s",
            p.time * 1e6,
            p.step,
            p.dt,
            pss
        ));
    };
    let result = pool.install(|| {
        // The other workers poll for work through the run (see `hugoniot::parallel`).
        let _awake = hugoniot::parallel::KeepAwake::start();
        hugoniot::run::run(&loaded, &opts, &mut on_progress)
    });
    bar.finish_and_clear();
    match result {
        Ok(s) => {
            if loaded.scenario.output.plots {
                match pool.install(|| plots::plot_run(&s.output_directory, &[])) {
                    Ok(files) if !quiet => println!(
                        "  plots               {} PNG files in {}",
                        files.len(),
                        s.output_directory.join("plots").display()
                    ),
                    Ok(_) => {}
                    Err(e) => {
                        eprintln!("error: writing the plots: {e:#}");
                        return 4;
                    }
                }
            }
            if !quiet {
                print_summary(&s);
            }
            0
        }
        Err(e) => {
            if let hugoniot::run::RunError::Interrupted { output, .. } = &e {
                eprintln!("{e}");
                eprintln!(
                    "  resume with: hugoniot run {} --output {} --resume",
                    path.display(),
                    output.display()
                );
            } else {
                eprintln!("error: {e}");
            }
            e.exit_code()
        }
    }
}

fn print_summary(s: &RunSummary) {
    println!("run finished: {}", s.output_directory.display());
    println!("  particles           {}", s.particles);
    println!("  steps               {}", s.steps);
    println!("  threads             {}", s.threads);
    println!("  wall time           {:.2} s", s.wall_seconds);
    println!("  particle-steps/s    {:.3e}", s.particle_steps_per_second);
    if s.elements > 0 {
        let t = s.stage_seconds.total().max(1e-300);
        println!("  elements            {}", s.elements);
        println!("  element-steps/s     {:.3e}", s.element_steps_per_second);
        println!(
            "  step shares         {:.1}% element update, {:.1}% SPH-FE contact and walls on nodes, {:.1}% particles and output",
            100.0 * s.stage_seconds.fe_elements / t,
            100.0 * s.stage_seconds.fe_contact / t,
            100.0 * (t - s.stage_seconds.fe_elements - s.stage_seconds.fe_contact) / t
        );
    }
    println!("  mean neighbours     {:.1}", s.mean_neighbours);
    println!(
        "  neighbour searches  {} of every list; {} lists searched again one by one \
         (the other steps reused the lists or the Verlet skin's candidates)",
        s.neighbour_searches, s.neighbour_lists_refreshed
    );
    println!(
        "  pair passes         {}",
        if s.fused_passes {
            "1 and 2 in one loop (pass 1's time is in pass 2's stage)"
        } else {
            "1, then 2"
        }
    );
    println!(
        "  energy error        {:.3e} of the initial kinetic energy",
        s.energy_error
    );
    println!(
        "  max pressure        {:.6} GPa at {:.4} us",
        s.max_pressure / 1e9,
        s.max_pressure_time * 1e6
    );
    println!(
        "  min pressure        {:.6} GPa at {:.4} us",
        s.min_pressure / 1e9,
        s.min_pressure_time * 1e6
    );
    for (k, v) in &s.metrics {
        if let Some(name) = k
            .strip_prefix("wall.")
            .and_then(|k| k.strip_suffix(".impulse_normal"))
        {
            println!("{}", wall_line(&s.metrics, name, *v));
            if let Some(mean) = wall_metric(&s.metrics, name)("steady_pressure") {
                for line in steady_lines(&s.metrics, name, mean) {
                    println!("{line}");
                }
            }
        }
        if let Some(name) = k.strip_suffix(".hel") {
            println!(
                "  HEL {:<26} {:.4} GPa (rho0 C_L v_HEL / 2, from the first plateau)",
                name.trim_start_matches("probe."),
                v / 1e9
            );
        }
        if let Some(name) = k.strip_suffix(".first_plateau") {
            let start = s
                .metrics
                .get(&format!("{k}_start"))
                .copied()
                .unwrap_or(f64::NAN);
            let end = s
                .metrics
                .get(&format!("{k}_end"))
                .copied()
                .unwrap_or(f64::NAN);
            println!(
                "  first plateau {:<16} {v:.6} from {:.4} to {:.4} us",
                name.trim_start_matches("probe."),
                start * 1e6,
                end * 1e6
            );
        }
        if let Some(name) = k.strip_suffix(".plateau") {
            let name = name.trim_start_matches("probe.");
            let start = s
                .metrics
                .get(&format!("{k}_start"))
                .copied()
                .unwrap_or(f64::NAN);
            let end = s
                .metrics
                .get(&format!("{k}_end"))
                .copied()
                .unwrap_or(f64::NAN);
            let (val, unit) = if name.ends_with("pressure") {
                (v / 1e9, "GPa")
            } else if name.contains("velocity") {
                (*v, "m/s")
            } else {
                (*v, "")
            };
            println!(
                "  plateau {name:<22} {val:.6} {unit} from {:.4} to {:.4} us",
                start * 1e6,
                end * 1e6
            );
        }
    }
}

/// The summary metric `wall.NAME.KEY`, by KEY.
fn wall_metric<'a>(
    metrics: &'a BTreeMap<String, f64>,
    name: &'a str,
) -> impl Fn(&str) -> Option<f64> + 'a {
    move |key| metrics.get(&format!("wall.{name}.{key}")).copied()
}

/// A wall's impulse and shock, from a run's summary metrics: the line `hugoniot run` prints.
fn wall_line(metrics: &BTreeMap<String, f64>, name: &str, impulse: f64) -> String {
    let get = wall_metric(metrics, name);
    let mut line =
        format!("  wall {name:<25} impulse {impulse:.4e} N s (normal, the modelled particles)");
    if let (Some(p), Some(t)) = (get("centre_peak"), get("centre_peak_time")) {
        line += &format!("; centre cell peak {:.4} MPa at {:.3} us", p / 1e6, t * 1e6);
        if let Some(f) = get("centre_peak_1mhz") {
            line += &format!(" (1 MHz low-pass {:.4} MPa)", f / 1e6);
        }
    }
    if let Some(p_h) = get("p_h") {
        line += &format!("; Wilbeck p_H {:.4} MPa", p_h / 1e6);
    }
    if let Some(d) = get("shock_duration") {
        line += &format!(", shock duration {:.3} us", d * 1e6);
    }
    if let Some(m) = get("centre_shock_mean") {
        line += &format!(", shock plateau {:.4} MPa", m / 1e6);
    }
    line
}

/// A wall's steady pressure over [T/3, 2T/3] against Wilbeck's, from a run's summary
/// metrics, and a warning when the centre cell drifts across the window (see
/// `wall_gauge::window_drift`): the lines `hugoniot run` prints.
fn steady_lines(metrics: &BTreeMap<String, f64>, name: &str, mean: f64) -> Vec<String> {
    let get = wall_metric(metrics, name);
    let ms = |t: Option<f64>| t.unwrap_or(f64::NAN) * 1e3;
    let mut line = format!(
        "  steady {name:<23} {:.4} MPa, the centre cell over [{:.4}, {:.4}] ms",
        mean / 1e6,
        ms(get("steady_window_start")),
        ms(get("steady_window_end"))
    );
    if let Some(w) = get("steady_pressure_wilbeck") {
        line += &format!(
            " (rho0 v^2/2 = {:.4} MPa: {:+.1}%)",
            w / 1e6,
            100.0 * (mean / w - 1.0)
        );
    }
    if let Some(node) = get("steady_pressure_node") {
        line += &format!("; centre node {:.4} MPa", node / 1e6);
    }
    let mut lines = vec![line];
    if let (Some(d), Some(first), Some(last)) = (
        get("steady_drift"),
        get("steady_first_third"),
        get("steady_last_third"),
    ) {
        if d.abs() > hugoniot::diagnostics::wall_gauge::STEADY_DRIFT_WARN {
            lines.push(format!(
                "  warning: wall `{name}`: the centre cell is not steady over that window: \
                 {:.4} MPa over its first third, {:.4} MPa over its last ({:+.0}% of the mean), \
                 so its mean is not a steady pressure (a longer projectile has a steady phase: \
                 docs/validation.md, V5)",
                first / 1e6,
                last / 1e6,
                100.0 * d
            ));
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Summary metrics of a wall named `plate`.
    fn plate(pairs: &[(&str, f64)]) -> BTreeMap<String, f64> {
        pairs
            .iter()
            .map(|(k, v)| (format!("wall.plate.{k}"), *v))
            .collect()
    }

    fn bird(drift: f64) -> BTreeMap<String, f64> {
        plate(&[
            ("steady_pressure", 5.58e6),
            ("steady_window_start", 1.0e-3 / 3.0),
            ("steady_window_end", 2.0e-3 / 3.0),
            ("steady_pressure_wilbeck", 5.2e6),
            ("steady_pressure_node", 5.35e6),
            ("steady_first_third", 6.0e6),
            ("steady_last_third", 6.0e6 + drift * 5.58e6),
            ("steady_drift", drift),
        ])
    }

    #[test]
    fn a_drifting_centre_cell_is_reported_as_not_steady() {
        let lines = steady_lines(&bird(-0.3), "plate", 5.58e6);
        assert_eq!(lines.len(), 2, "{lines:?}");
        assert!(
            lines[0].contains("5.5800 MPa")
                && lines[0].contains("[0.3333, 0.6667] ms")
                && lines[0].contains("5.2000 MPa: +7.3%")
                && lines[0].contains("centre node 5.3500 MPa"),
            "{}",
            lines[0]
        );
        assert!(
            lines[1].contains("wall `plate`")
                && lines[1].contains("not steady")
                && lines[1].contains("6.0000 MPa over its first third")
                && lines[1].contains("4.3260 MPa over its last (-30% of the mean)"),
            "{}",
            lines[1]
        );
        // Within the 10% no warning; a run without the drift metrics gets none either.
        assert_eq!(steady_lines(&bird(0.05), "plate", 5.58e6).len(), 1);
        let mut m = bird(-0.3);
        m.remove("wall.plate.steady_drift");
        assert_eq!(steady_lines(&m, "plate", 5.58e6).len(), 1);
    }

    #[test]
    fn the_wall_line_has_what_the_run_measured() {
        let m = plate(&[
            ("centre_peak", 2.071e8),
            ("centre_peak_time", 2.5e-6),
            ("centre_peak_1mhz", 2.0e8),
            ("p_h", 1.8169e8),
            ("shock_duration", 3.71e-6),
            ("centre_shock_mean", 1.764e8),
        ]);
        let line = wall_line(&m, "plate", 0.125);
        for want in [
            "impulse 1.2500e-1 N s",
            "centre cell peak 207.1000 MPa at 2.500 us",
            "(1 MHz low-pass 200.0000 MPa)",
            "Wilbeck p_H 181.6900 MPa",
            "shock duration 3.710 us",
            "shock plateau 176.4000 MPa",
        ] {
            assert!(line.contains(want), "{want:?} not in {line}");
        }
        // A wall that saw no contact has only its impulse.
        let bare = wall_line(&BTreeMap::new(), "plate", 0.0);
        assert!(
            bare.contains("impulse 0.0000e0 N s") && !bare.contains("peak"),
            "{bare}"
        );
    }
}
