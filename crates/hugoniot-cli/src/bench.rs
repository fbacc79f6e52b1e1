//! `hugoniot bench`: the fixed speed cases (full solid physics: Mie-Gruneisen, elastic-
//! perfectly-plastic strength with the Jaumann rate, artificial viscosity, variable h),
//! with particle-steps/s, pair interactions/s, memory per particle and the share of the
//! step in each stage.
//!
//! `plate-1d` is V1 run to its end through `run::run` (outputs to a temporary directory,
//! reduced to one history row per 1% of the run and snapshots at the start and end), with
//! the library's `al2024` (which carries strength) in place of the hydrodynamic material.
//! The others drive `Simulation` directly for a fixed number of steps (after two warm-up
//! steps that are not counted), so their output stage is zero.

use hugoniot::scenario::Loaded;
use hugoniot::simulation::Simulation;
use hugoniot::timing::StageTimes;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The cases, in the order they run (and smallest first, so the process's peak memory
/// grows with them).
pub const CASES: &[(&str, &str)] = &[
    (
        "plate-1d",
        "V1 with strength (al2024), 4400 particles, the whole 8 us run",
    ),
    (
        "plate-2d",
        "V2 at the paper's resolution, 42 000 particles, 200 steps",
    ),
    (
        "impact-3d",
        "Al 2024 sphere r 5 mm at 1 km/s into a 30 x 30 x 5 mm plate, 0.25 mm, 50 steps",
    ),
];

/// Steps not counted before a fixed-step measurement (first-touch of the arrays).
pub const WARMUP_STEPS: u64 = 2;

/// One measured run of a case.
#[derive(Debug, Clone)]
pub struct Measurement {
    pub case: &'static str,
    pub dimension: usize,
    pub threads: usize,
    pub particles: usize,
    pub steps: u64,
    /// The whole scenario through `run::run` (true) or a fixed number of steps.
    pub whole_run: bool,
    pub wall_seconds: f64,
    /// Mean neighbours per particle at the end (as `run::run` reports it).
    pub mean_neighbours: f64,
    /// VmHWM of /proc/self/status after the run, bytes (None where it cannot be read).
    pub peak_rss_bytes: Option<u64>,
    /// Whether the peak was reset before this run (/proc/self/clear_refs); otherwise it is
    /// the peak of the whole process so far.
    pub peak_rss_reset: bool,
    pub stage_seconds: StageTimes,
    /// The wall seconds of every repetition, in the order they ran (`--repeat`); the
    /// figures above are those of the fastest.
    pub repeat_wall_seconds: Vec<f64>,
    /// `clock_probe` on every worker thread at once, just before the run, GHz (empty where
    /// the probe does not run: not x86-64).
    pub clock_ghz: Vec<f64>,
    /// The case ran with `[sph] precision = "mixed"` (`--precision mixed`).
    pub mixed: bool,
}

impl Measurement {
    pub fn particle_steps_per_second(&self) -> f64 {
        if self.wall_seconds > 0.0 {
            self.particles as f64 * self.steps as f64 / self.wall_seconds
        } else {
            0.0
        }
    }

    pub fn pair_interactions_per_second(&self) -> f64 {
        self.particle_steps_per_second() * self.mean_neighbours
    }

    pub fn bytes_per_particle(&self) -> Option<f64> {
        self.peak_rss_bytes
            .map(|b| b as f64 / self.particles.max(1) as f64)
    }

    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "case": self.case,
            "dimension": self.dimension,
            "threads": self.threads,
            "particles": self.particles,
            "steps": self.steps,
            "whole_run": self.whole_run,
            "precision": if self.mixed { "mixed" } else { "double" },
            "warmup_steps": if self.whole_run { 0 } else { WARMUP_STEPS },
            "wall_seconds": self.wall_seconds,
            "particle_steps_per_second": self.particle_steps_per_second(),
            "pair_interactions_per_second": self.pair_interactions_per_second(),
            "mean_neighbours": self.mean_neighbours,
            "peak_rss_bytes": self.peak_rss_bytes,
            "peak_rss_reset": self.peak_rss_reset,
            "memory_per_particle_bytes": self.bytes_per_particle(),
            "stage_seconds": self.stage_seconds.to_json(),
            "stage_share": self.stage_seconds.shares_json(),
            "repeats": self.repeat_wall_seconds.len(),
            "repeat_wall_seconds": self.repeat_wall_seconds,
            "clock_probe_ghz": self.clock_ghz,
        })
    }
}

/// Why a bench run did not finish.
#[derive(Debug)]
pub enum BenchError {
    /// Unknown case or bad argument (exit code 2).
    Input(String),
    /// The run became unstable (exit code 3).
    Unstable(String),
    /// A file could not be written (exit code 4).
    Io(String),
}

impl BenchError {
    pub fn exit_code(&self) -> i32 {
        match self {
            BenchError::Input(_) => 2,
            BenchError::Unstable(_) => 3,
            BenchError::Io(_) => 4,
        }
    }
}

impl std::fmt::Display for BenchError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BenchError::Input(s) | BenchError::Unstable(s) | BenchError::Io(s) => f.write_str(s),
        }
    }
}

/// The case named `name`, or an error listing the cases.
pub fn check_case(name: &str) -> Result<&'static str, BenchError> {
    CASES
        .iter()
        .map(|(n, _)| *n)
        .find(|n| *n == name)
        .ok_or_else(|| {
            let names: Vec<&str> = CASES.iter().map(|(n, _)| *n).collect();
            BenchError::Input(format!(
                "no bench case named `{name}`; the cases are: {}",
                names.join(", ")
            ))
        })
}

fn example(name: &str) -> &'static str {
    crate::examples::ALL
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .expect("shipped example")
}

fn parse(text: &str) -> Result<Loaded, BenchError> {
    hugoniot::scenario::parse(text, None).map_err(|e| BenchError::Input(e.to_string()))
}

/// The scenario of `case` and its fixed step count (None: the whole run).
fn scenario(case: &str) -> Result<(Loaded, Option<u64>), BenchError> {
    match case {
        "plate-1d" => {
            let mut l = parse(example("plate_impact_1d"))?;
            let sc = &mut l.scenario;
            let al = hugoniot::material::library::lookup("al2024").expect("library al2024");
            sc.materials = vec![al];
            for b in &mut sc.bodies {
                b.material = 0;
            }
            sc.probes.clear();
            sc.profiles.clear();
            sc.time.output_every = sc.time.end;
            sc.time.history_every = Some(sc.time.end / 100.0);
            sc.output.plots = false;
            Ok((l, None))
        }
        "plate-2d" => Ok((parse(example("plate_impact_2d"))?, Some(200))),
        "impact-3d" => Ok((parse(example("bench_impact_3d"))?, Some(50))),
        _ => Err(check_case(case)
            .err()
            .unwrap_or_else(|| BenchError::Input(format!("bench case `{case}` has no scenario")))),
    }
}

/// VmHWM (peak resident set) of this process, bytes.
fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Reset VmHWM to the current resident set (Linux: `5` into /proc/self/clear_refs), after
/// handing the memory the earlier runs freed back to the system: glibc keeps freed memory in
/// its per-thread arenas, and a run on more threads would otherwise start from the
/// resident set the last one left (its figure 10-40% high, and varying).
fn reset_peak_rss() -> bool {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only releases free memory of the allocator's own arenas.
    unsafe {
        libc::malloc_trim(0);
    }
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

struct Raw {
    particles: usize,
    steps: u64,
    wall: f64,
    mean_neighbours: f64,
    stages: StageTimes,
}

fn fixed_steps<const D: usize>(loaded: &Loaded, steps: u64) -> Result<Raw, BenchError> {
    let mut sim = Simulation::<D>::new(loaded).map_err(|e| BenchError::Input(e.to_string()))?;
    let step = |sim: &mut Simulation<D>| {
        let dt = sim.dt_stable;
        sim.advance(dt).map_err(|d| {
            BenchError::Unstable(format!(
                "the run became unstable at step {}: particle {} has {} = {:e}",
                sim.steps, d.particle, d.quantity, d.value
            ))
        })
    };
    for _ in 0..WARMUP_STEPS {
        step(&mut sim)?;
    }
    sim.stage_times = StageTimes::default();
    let t0 = Instant::now();
    for _ in 0..steps {
        step(&mut sim)?;
    }
    let wall = t0.elapsed().as_secs_f64();
    Ok(Raw {
        particles: sim.len(),
        steps,
        wall,
        mean_neighbours: sim.sph.mean_neighbours(),
        stages: sim.stage_times,
    })
}

fn whole_run(loaded: &Loaded, dir: &Path) -> Result<Raw, BenchError> {
    let opts = hugoniot::run::RunOptions {
        output: Some(dir.to_path_buf()),
        force: true,
        ..Default::default()
    };
    let s = hugoniot::run::run(loaded, &opts, &mut |_| {}).map_err(|e| match e.exit_code() {
        3 => BenchError::Unstable(e.to_string()),
        4 => BenchError::Io(e.to_string()),
        _ => BenchError::Input(e.to_string()),
    })?;
    Ok(Raw {
        particles: s.particles,
        steps: s.steps,
        wall: s.wall_seconds,
        mean_neighbours: s.mean_neighbours,
        stages: s.stage_seconds,
    })
}

/// A fresh temporary directory for a whole run's outputs.
fn temp_dir(case: &str, threads: usize) -> PathBuf {
    std::env::temp_dir().join(format!(
        "hugoniot-bench-{}-{case}-{threads}",
        std::process::id()
    ))
}

/// Run `case` on `threads` threads; `steps` overrides the case's length (then every case,
/// plate-1d included, runs that many steps of `Simulation` directly); `mixed` runs it with
/// `[sph] precision = "mixed"`.
pub fn measure(
    case: &str,
    threads: usize,
    steps: Option<u64>,
    mixed: bool,
) -> Result<Measurement, BenchError> {
    let case = check_case(case)?;
    let (mut loaded, fixed) = scenario(case)?;
    if mixed {
        let sph = &mut loaded.scenario.sph;
        if let Some((key, why)) = hugoniot::physics::mixed::unsupported(sph) {
            return Err(BenchError::Input(format!(
                "bench case `{case}` cannot run with --precision mixed: its `sph.{key}`: {why}"
            )));
        }
        sph.precision = hugoniot::scenario::Precision::Mixed;
    }
    let fixed = steps.or(fixed);
    let dim = loaded.scenario.dimension;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| BenchError::Io(format!("cannot start {threads} threads: {e}")))?;
    // Every worker at once, as the run will load them.
    let clock_ghz: Vec<f64> = pool
        .broadcast(|_| clock_probe())
        .into_iter()
        .flatten()
        .collect();
    let reset = reset_peak_rss();
    let raw = pool.install(|| {
        let _awake = hugoniot::parallel::KeepAwake::start();
        match fixed {
            Some(n) => match dim {
                1 => fixed_steps::<1>(&loaded, n),
                2 => fixed_steps::<2>(&loaded, n),
                _ => fixed_steps::<3>(&loaded, n),
            },
            None => {
                let dir = temp_dir(case, threads);
                let r = whole_run(&loaded, &dir);
                let _ = std::fs::remove_dir_all(&dir);
                r
            }
        }
    })?;
    Ok(Measurement {
        case,
        dimension: dim,
        threads,
        particles: raw.particles,
        steps: raw.steps,
        whole_run: fixed.is_none(),
        wall_seconds: raw.wall,
        mean_neighbours: raw.mean_neighbours,
        peak_rss_bytes: peak_rss_bytes(),
        peak_rss_reset: reset,
        stage_seconds: raw.stages,
        repeat_wall_seconds: vec![raw.wall],
        clock_ghz,
        mixed,
    })
}

/// The fastest of the repetitions of one case on one thread count, carrying every
/// repetition's wall seconds. A shared machine can only slow a run down, so the fastest is
/// the figure closest to what the code does; the spread says how noisy the machine was.
pub fn fastest(runs: Vec<Measurement>) -> Measurement {
    let walls: Vec<f64> = runs.iter().map(|m| m.wall_seconds).collect();
    let mut best = runs
        .into_iter()
        .min_by(|a, b| a.wall_seconds.total_cmp(&b.wall_seconds))
        .expect("at least one run");
    best.repeat_wall_seconds = walls;
    best
}

/// The table header `row` lines up with.
pub fn header() -> String {
    let stages: Vec<String> = SHORT
        .iter()
        .map(|s| format!("{:>5}", format!("{s}%")))
        .collect();
    format!(
        "{:<10} {:>7} {:>9} {:>6} {:>9} {:>12} {:>12} {:>6} {:>7}  {}\n",
        "case",
        "threads",
        "particles",
        "steps",
        "wall s",
        "part-steps/s",
        "pairs/s",
        "neigh",
        "B/part",
        stages.join(" ")
    )
}

/// The short stage names of the table (its header, the stages' speed-ups), in the order
/// of `StageTimes::NAMES`.
const SHORT: [&str; hugoniot::timing::STAGES] =
    ["nbr", "p1", "cons", "p2", "int", "out", "fe", "fec"];

/// Each stage's speed-up of `m` over `base` (the same case on one thread): the base's
/// seconds in the stage over m's, in the order of `StageTimes::NAMES`; None where either
/// run timed nothing in it. Where every stage gains about alike, a low efficiency is each
/// thread doing the same work slower (on a shared host: the other tenants, the shared
/// cache and memory), not a stage that runs on one thread or waits.
pub fn stage_speed_ups(
    m: &Measurement,
    base: &Measurement,
) -> [Option<f64>; hugoniot::timing::STAGES] {
    let (a, b) = (base.stage_seconds.seconds(), m.stage_seconds.seconds());
    std::array::from_fn(|k| (a[k] > 0.0 && b[k] > 0.0).then(|| a[k] / b[k]))
}

/// The line under a run's row with its `stage_speed_ups` over `base`.
pub fn stage_row(m: &Measurement, base: &Measurement) -> String {
    let parts: Vec<String> = stage_speed_ups(m, base)
        .iter()
        .zip(SHORT)
        .filter_map(|(x, name)| x.map(|x| format!("{name} x{x:.2}")))
        .collect();
    format!(
        "{:<10} {:>7} by stage (1 thread's seconds over these): {}\n",
        "",
        "",
        parts.join(", ")
    )
}

/// The slowest worker's clock probe before a run, GHz (None where it did not run).
fn slowest_clock(m: &Measurement) -> Option<f64> {
    m.clock_ghz
        .iter()
        .copied()
        .filter(|c| c.is_finite() && *c > 0.0)
        .reduce(f64::min)
}

/// The parallel efficiency of `m` over `base` (the same case on one thread), in percent, as
/// if m's slowest worker had run at the clock base's did: on a shared host the two runs
/// often get different clocks, and a run at 2.99 GHz against one at 3.22 GHz reads 7% low
/// for that alone. None where either run has no clock probe.
pub fn efficiency_at_equal_clocks(m: &Measurement, base: &Measurement) -> Option<f64> {
    let (cm, cb) = (slowest_clock(m)?, slowest_clock(base)?);
    let x = m.particle_steps_per_second() / base.particle_steps_per_second();
    Some(100.0 * x / m.threads as f64 * base.threads as f64 * cb / cm)
}

/// One line of the table: the figures of `m`, the stage shares in percent, and the
/// speed-up over `base` (the same case on one thread) where given.
pub fn row(m: &Measurement, base: Option<&Measurement>) -> String {
    let mem = m
        .bytes_per_particle()
        .map_or("-".to_string(), |b| format!("{b:.0}"));
    let mut s = format!(
        "{:<10} {:>7} {:>9} {:>6} {:>9.2} {:>12.3e} {:>12.3e} {:>6.1} {:>7}  ",
        m.case,
        m.threads,
        m.particles,
        m.steps,
        m.wall_seconds,
        m.particle_steps_per_second(),
        m.pair_interactions_per_second(),
        m.mean_neighbours,
        mem
    );
    for share in m.stage_seconds.shares() {
        s += &format!("{:>5.1} ", 100.0 * share);
    }
    if let Some(b) = base {
        let x = m.particle_steps_per_second() / b.particle_steps_per_second();
        let efficiency = 100.0 * x / m.threads as f64 * b.threads as f64;
        s += &format!(" x{x:.2} ({efficiency:.0}% efficiency");
        if let Some(e) = efficiency_at_equal_clocks(m, b) {
            s += &format!("; {e:.0}% at the 1-thread run's clock");
        }
        s += ")";
    }
    let walls = &m.repeat_wall_seconds;
    if walls.len() > 1 {
        let hi = walls.iter().cloned().fold(f64::MIN, f64::max);
        s += &format!(
            " fastest of {} (wall {:.2}-{:.2} s)",
            walls.len(),
            m.wall_seconds,
            hi
        );
    }
    if let Some(c) = m.clock_ghz.iter().copied().reduce(f64::min) {
        s += &format!(" clock {c:.2} GHz");
    }
    s.truncate(s.trim_end().len());
    s.push('\n');
    s
}

/// The CPU as Linux names it (`/proc/cpuinfo`: model name, with the x86 family and model,
/// which tell AMD's generations apart), or "unknown".
pub fn cpu_model() -> String {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let field = |key: &str| cpuinfo_field(&info, key).map(str::to_string);
    match (field("model name"), field("cpu family"), field("model")) {
        (Some(name), Some(fam), Some(model)) => format!("{name} (family {fam}, model {model})"),
        (Some(name), _, _) => name,
        _ => "unknown".to_string(),
    }
}

/// The clock of one core as a program sees it, GHz: the rate of a chain of dependent
/// integer additions, one a cycle on the x86-64 cores of the last two decades, so the
/// cycles per second the thread actually gets. The fastest of five slices of about 3 ms
/// (about 15 ms in all). On a shared or virtual machine it falls below the nominal clock
/// when the host runs the core slower or gives it to another guest part of the time; it
/// does not see a neighbour on the core's other hyperthread (one addition a cycle leaves
/// the core's other units free). `None` off x86-64.
pub fn clock_probe() -> Option<f64> {
    #[cfg(target_arch = "x86_64")]
    {
        const ITERS: u64 = 1 << 20;
        const ADDS: u64 = 8;
        let mut best = 0.0f64;
        for _ in 0..5 {
            let t = Instant::now();
            let mut x: u64 = 0;
            let mut n = ITERS;
            // SAFETY: register arithmetic only (no memory, no stack).
            unsafe {
                std::arch::asm!(
                    "2:",
                    "add {x}, 1",
                    "add {x}, 1",
                    "add {x}, 1",
                    "add {x}, 1",
                    "add {x}, 1",
                    "add {x}, 1",
                    "add {x}, 1",
                    "add {x}, 1",
                    "dec {n}",
                    "jnz 2b",
                    x = inout(reg) x,
                    n = inout(reg) n,
                    options(nomem, nostack),
                );
            }
            let dt = t.elapsed().as_secs_f64();
            debug_assert_eq!((x, n), (ITERS * ADDS, 0));
            if dt > 0.0 {
                best = best.max((ITERS * ADDS) as f64 / dt / 1e9);
            }
        }
        (best > 0.0).then_some(best)
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        None
    }
}

/// The value of the first line `key : value` of `/proc/cpuinfo`'s text (the first CPU's).
fn cpuinfo_field<'a>(info: &'a str, key: &str) -> Option<&'a str> {
    info.lines()
        .find(|l| l.split(':').next().map(str::trim) == Some(key))
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim())
}

/// The nominal clock Linux reports for the first CPU (`/proc/cpuinfo`: cpu MHz), MHz.
pub fn nominal_mhz() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    cpuinfo_field(&info, "cpu MHz")?.parse().ok()
}

/// The line printed above the table: the CPU, the threads available, the vector
/// instructions the pair loops use, and the clock probe against the nominal clock.
/// Figures compare only on the same machine, and on a shared one only at the same clock.
pub fn machine_line(available_threads: usize) -> String {
    let clock = match (clock_probe(), nominal_mhz()) {
        (Some(c), Some(n)) => format!("; clock probe {c:.2} GHz (nominal {:.2})", n / 1e3),
        (Some(c), None) => format!("; clock probe {c:.2} GHz"),
        _ => String::new(),
    };
    format!(
        "machine: {}, {available_threads} threads; pair loops on {} (HUGONIOT_SIMD narrows it){clock}\n",
        cpu_model(),
        hugoniot::physics::isa::isa().name()
    )
}

/// The JSON document `--json` writes: each run on more than one thread also gets
/// `stage_speed_up` (`stage_speed_ups` over the same case's run on one thread, where
/// there is one), `efficiency_percent` and, where both runs probed their clocks,
/// `efficiency_at_equal_clocks_percent` (`efficiency_at_equal_clocks`).
pub fn json(runs: &[Measurement], available_threads: usize) -> serde_json::Value {
    let docs: Vec<serde_json::Value> = runs
        .iter()
        .map(|m| {
            let mut doc = m.to_json();
            let base = runs
                .iter()
                .find(|b| b.case == m.case && b.threads == 1 && m.threads > 1);
            if let (Some(b), Some(map)) = (base, doc.as_object_mut()) {
                let ups: serde_json::Map<String, serde_json::Value> = StageTimes::NAMES
                    .iter()
                    .zip(stage_speed_ups(m, b))
                    .filter_map(|(name, x)| x.map(|x| (name.to_string(), x.into())))
                    .collect();
                map.insert("stage_speed_up".into(), ups.into());
                let x = m.particle_steps_per_second() / b.particle_steps_per_second();
                map.insert(
                    "efficiency_percent".into(),
                    (100.0 * x / m.threads as f64).into(),
                );
                if let Some(e) = efficiency_at_equal_clocks(m, b) {
                    map.insert("efficiency_at_equal_clocks_percent".into(), e.into());
                }
            }
            doc
        })
        .collect();
    serde_json::json!({
        "hugoniot_version": env!("CARGO_PKG_VERSION"),
        "available_threads": available_threads,
        "cpu": cpu_model(),
        "vector_instructions": hugoniot::physics::isa::isa().name(),
        "nominal_mhz": nominal_mhz(),
        "stages": StageTimes::NAMES,
        "note": "memory_per_particle_bytes is the process's peak resident set (VmHWM) over \
                 the particle count: the peak was reset before each run where \
                 peak_rss_reset is true, else it is the peak of the whole process so far; \
                 pair interactions = particle-steps x mean neighbours at the end; \
                 clock_probe_ghz is the rate of a chain of dependent additions (one a \
                 cycle) on each worker just before the run, the clock the run's threads \
                 got",
        "runs": docs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(threads: usize, wall: f64, clock: &[f64]) -> Measurement {
        Measurement {
            case: "impact-3d",
            dimension: 3,
            threads,
            particles: 1000,
            steps: 10,
            whole_run: false,
            wall_seconds: wall,
            mean_neighbours: 50.0,
            peak_rss_bytes: None,
            peak_rss_reset: false,
            stage_seconds: StageTimes::default(),
            repeat_wall_seconds: vec![wall],
            clock_ghz: clock.to_vec(),
            mixed: false,
        }
    }

    #[test]
    fn efficiency_is_scaled_by_the_clocks_of_the_two_runs() {
        // Twice as fast on two threads, at the same clock: 100%.
        let one = run(1, 10.0, &[3.2]);
        let same = run(2, 5.0, &[3.2, 3.3]);
        let e = efficiency_at_equal_clocks(&same, &one).unwrap();
        assert!((e - 100.0).abs() < 1e-9, "{e}");
        // 1.74 times as fast with its slowest worker at 2.99 GHz against 3.22: 87% as
        // measured, 94% at the 1-thread run's clock.
        let one = run(1, 17.4, &[3.22]);
        let slow = run(2, 10.0, &[2.99, 3.1]);
        let e = efficiency_at_equal_clocks(&slow, &one).unwrap();
        assert!((e - 87.0 * 3.22 / 2.99).abs() < 1e-9, "{e}");
        let line = row(&slow, Some(&one));
        assert!(
            line.contains("x1.74 (87% efficiency; 94% at the 1-thread run's clock)"),
            "{line}"
        );
        // Without a probe (not x86-64): no scaled figure.
        let bare = run(2, 10.0, &[]);
        assert_eq!(efficiency_at_equal_clocks(&bare, &one), None);
        assert!(row(&bare, Some(&one)).contains("x1.74 (87% efficiency)"));
    }
}
