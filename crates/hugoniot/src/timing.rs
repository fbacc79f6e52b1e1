//! Wall-clock seconds per stage of the time step: a few `Instant::now()` per step, always
//! on. `Simulation` accumulates the solver stages; `run::run` adds the output time.

use std::time::Instant;

/// The number of stages.
pub const STAGES: usize = 8;

/// Seconds spent in each stage of the step, accumulated since the `Simulation` was built
/// (or since the field was last reset).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    /// Smoothing lengths, symmetry and mirror-wall ghosts, neighbour lists.
    pub neighbours: f64,
    /// Pass 1: velocity gradient, kernel-gradient correction, summation density.
    pub pass1: f64,
    /// EOS, deviatoric stress (strength predictor and corrector), failure.
    pub constitutive: f64,
    /// Pass 2: artificial stress, momentum and energy rates, wall contact.
    pub pass2: f64,
    /// Kick, drift, state check and the stable time step.
    pub integration: f64,
    /// Histories, probes, snapshots, profiles and wall records (`run::run` only).
    pub output: f64,
    /// The finite-element bodies' element update (strain rate, constitutive update,
    /// hourglass and bulk-viscosity forces, erosion) and the assembly of nodal forces.
    pub fe_elements: f64,
    /// The contact between SPH particles and element faces, and the walls on the nodes.
    pub fe_contact: f64,
}

impl StageTimes {
    /// The stage names as written in summary.json and by `hugoniot bench`, in the order
    /// of `seconds`.
    pub const NAMES: [&'static str; STAGES] = [
        "neighbour_search",
        "pass1_kinematics",
        "constitutive",
        "pass2_momentum_energy",
        "integration",
        "output",
        "fe_elements",
        "fe_contact",
    ];

    /// The seconds per stage, in the order of `NAMES`.
    pub fn seconds(&self) -> [f64; STAGES] {
        [
            self.neighbours,
            self.pass1,
            self.constitutive,
            self.pass2,
            self.integration,
            self.output,
            self.fe_elements,
            self.fe_contact,
        ]
    }

    /// The sum over the stages, s.
    pub fn total(&self) -> f64 {
        self.seconds().iter().sum()
    }

    /// Each stage's share of `total` (zeros when nothing was timed).
    pub fn shares(&self) -> [f64; STAGES] {
        let t = self.total();
        self.seconds().map(|s| if t > 0.0 { s / t } else { 0.0 })
    }

    /// `{ name: seconds }` in the order of `NAMES`.
    pub fn to_json(&self) -> serde_json::Value {
        self.json_map(&self.seconds())
    }

    /// `{ name: share }` in the order of `NAMES`.
    pub fn shares_json(&self) -> serde_json::Value {
        self.json_map(&self.shares())
    }

    /// (The finite-element stages only where they timed something: a run of particles
    /// reports the stages it always did.)
    fn json_map(&self, values: &[f64; STAGES]) -> serde_json::Value {
        let fe = self.fe_elements > 0.0 || self.fe_contact > 0.0;
        serde_json::Value::Object(
            Self::NAMES
                .iter()
                .zip(values)
                .filter(|(k, _)| fe || !k.starts_with("fe_"))
                .map(|(k, v)| (k.to_string(), serde_json::json!(v)))
                .collect(),
        )
    }
}

/// A stopwatch read in laps: `lap` gives the seconds since the last lap (or the start).
#[derive(Debug, Clone, Copy)]
pub struct Lap(Instant);

impl Lap {
    pub fn start() -> Self {
        Lap(Instant::now())
    }

    /// Seconds since the last lap; starts the next one.
    pub fn lap(&mut self) -> f64 {
        let now = Instant::now();
        let s = now.duration_since(self.0).as_secs_f64();
        self.0 = now;
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_sum_to_one_and_names_match() {
        let t = StageTimes {
            neighbours: 1.0,
            pass1: 2.0,
            constitutive: 3.0,
            pass2: 4.0,
            integration: 5.0,
            output: 5.0,
            fe_elements: 0.5,
            fe_contact: 0.5,
        };
        assert_eq!(t.total(), 21.0);
        assert!((t.shares().iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert_eq!(t.to_json()["pass2_momentum_energy"], 4.0);
        assert_eq!(StageTimes::default().shares(), [0.0; STAGES]);
    }
}
