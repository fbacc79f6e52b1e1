//! What can stop a run, and the exit code of each.

use crate::scenario::ScenarioError;
use crate::simulation::Instability;
use std::fmt;
use std::path::PathBuf;

/// What can stop a run.
#[derive(Debug)]
pub enum RunError {
    /// The scenario is wrong (exit code 2).
    Scenario(ScenarioError),
    /// The run was refused before it started: a checkpoint that cannot be resumed from, or
    /// an output directory of another scenario (exit code 2, bad input).
    Refused(String),
    /// The state became non-finite or unphysical (exit code 3).
    Unstable {
        step: u64,
        time: f64,
        body: String,
        detail: Instability,
        /// The step at whose start the last good state was taken (at most
        /// `GOOD_EVERY` steps before the failing one).
        good_step: u64,
        /// Where the last good state was written: its snapshot and its checkpoint.
        last_good: Option<(PathBuf, PathBuf)>,
    },
    /// An output could not be written (exit code 4).
    Io(std::io::Error),
    /// SIGINT or SIGTERM: a checkpoint was written (exit code 128 + signal).
    Interrupted {
        signal: i32,
        checkpoint: PathBuf,
        output: PathBuf,
    },
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::Scenario(e) => write!(f, "{e}"),
            RunError::Refused(s) => write!(f, "{s}"),
            RunError::Unstable {
                step,
                time,
                body,
                detail,
                good_step,
                last_good,
            } => {
                write!(
                    f,
                    "the run became unstable at step {step}, t = {time:.6e} s: particle {} of body `{body}` at {:?} m has {} = {:e} ({} neighbours)",
                    detail.particle, detail.position, detail.quantity, detail.value, detail.neighbours
                )?;
                if let Some((snap, ckpt)) = last_good {
                    write!(
                        f,
                        "\n  the last good state (the start of step {good_step}) is in {} and {}",
                        snap.display(),
                        ckpt.display()
                    )?;
                }
                write!(f, "\n  help: a smaller `time.cfl`, a finer `spacing` or more artificial viscosity usually cures this")
            }
            RunError::Io(e) => write!(f, "output failed: {e}"),
            RunError::Interrupted {
                signal,
                checkpoint,
                output,
            } => write!(
                f,
                "interrupted by {}: the state is saved in {}; run the same scenario with --output {} --resume to continue",
                signal_name(*signal),
                checkpoint.display(),
                output.display()
            ),
        }
    }
}

fn signal_name(signal: i32) -> String {
    match signal {
        2 => "SIGINT".into(),
        15 => "SIGTERM".into(),
        s => format!("signal {s}"),
    }
}

impl std::error::Error for RunError {}

impl RunError {
    /// Process exit code: 2 bad input (scenario, refused checkpoint or output directory),
    /// 3 unstable run, 4 I/O failure, 128 + the signal's number when interrupted.
    pub fn exit_code(&self) -> i32 {
        match self {
            RunError::Scenario(_) | RunError::Refused(_) => 2,
            RunError::Unstable { .. } => 3,
            RunError::Io(_) => 4,
            RunError::Interrupted { signal, .. } => 128 + signal,
        }
    }
}

impl From<ScenarioError> for RunError {
    fn from(e: ScenarioError) -> Self {
        RunError::Scenario(e)
    }
}

impl From<std::io::Error> for RunError {
    fn from(e: std::io::Error) -> Self {
        RunError::Io(e)
    }
}
