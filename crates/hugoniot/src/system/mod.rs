//! Systems: the bodies a simulation advances.
//!
//! A *system* owns the state of some bodies and knows how to evaluate their rates and step
//! them: today one SPH system ([`sph::SphSystem`]: the particles of every body, their rates,
//! neighbour lists, materials and ghosts); the next one is a finite-element shell. A
//! `Simulation` holds its systems and their coupling (`crate::contact`) and drives them
//! through the operations of [`System`], which name no model: the EOS, strength and failure
//! models stay inside the system that uses them.
//!
//! The data flow of one step (`Simulation::advance`, kick-drift-kick, see `integrate`):
//!
//! ```text
//!   system.constitutive_start(dt)       strength predictor (S* from S_n)
//!   system.kick_drift(dt)               v_half, x_{n+1}, predicted rho*, e*
//!   contact.begin_step()                keep the wall samples of the step's start
//!   evaluate():
//!     system: h, ghosts (ghosts::fill: symmetry planes, then mirror walls),
//!             neighbour lists, pass 1, EOS, pass 2
//!     contact.apply(...)                wall forces on the owned particles
//!     system: the ghosts are dropped
//!   system.kick(dt)                     v_{n+1}, rho_{n+1}, e_{n+1}
//!   contact.end_step(dt, ...)           impulse and work of the walls
//!   system.constitutive_end(dt)         strength corrector, EOS, failure
//!   system.end_step(dt)                 viscosity switch
//!   system.check_state(); stable_dt()   the next step
//! ```

pub mod sph;

use crate::checkpoint::Codec;
use crate::diagnostics::Energies;
use crate::simulation::Instability;

/// What the time loop asks of every system (see the module notes for the order of one
/// step). The rate evaluation itself is a system's own (the SPH system's takes the ghost
/// sources and the contact between its passes), as are its constitutive updates.
pub trait System {
    /// Owned particles or nodes.
    fn len(&self) -> usize;

    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The stable step of the system at its current state (CFL number `cfl`) and the
    /// particle or node that sets it.
    fn limiting(&self, cfl: f64) -> (f64, usize);

    /// The first half-kick and the drift over `dt` (the rates of the step's start).
    fn kick_drift(&mut self, dt: f64);

    /// The second half-kick over `dt` (the rates of the step's end).
    fn kick(&mut self, dt: f64);

    /// Kinetic, internal and elastic energy (the coupling adds its work).
    fn energies(&self) -> Energies;

    /// The first particle or node whose state is not finite or not physical.
    fn check_state(&self) -> Result<(), Instability>;

    /// Write or read the evolving state (checkpoints), always in the same order.
    fn transfer(&mut self, c: &mut impl Codec);
}
