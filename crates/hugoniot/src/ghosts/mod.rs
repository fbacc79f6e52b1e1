//! Ghost particles: the one seam through which boundaries add particles that a system does
//! not own.
//!
//! A ghost is a copy (mirrored, and later shifted or received) of a particle, placed after
//! the owned particles of a system's `Particles`: indices `0..n_owned` are owned, the
//! *ghost range* `n_owned..` holds the ghosts of the current rate evaluation. The pair
//! passes see owned particles and ghosts alike; everything outside a rate evaluation sees
//! the owned particles only (`SphSystem` removes the ghosts when the evaluation is done).
//!
//! A [`GhostSource`] is anything that fills part of the ghost range: today the symmetry
//! planes ([`symmetry::Symmetry`]) and the mirror walls ([`crate::contact::MirrorWalls`]);
//! periodic boundaries and MPI halos are the sources to come. [`fill`] calls the sources in
//! one fixed order (the order of the ghosts is part of the arithmetic: the neighbour lists,
//! and so the sums, follow it). [`GhostRange`] records, per ghost, the owned particle it
//! images and the reflection that maps that particle onto it, so that pass-1 results
//! (`mirror_matrices`, `mirror_symmetric`) and the scalars the EOS changes
//! (`sync_scalars`) can be carried over to the ghosts later in the evaluation.

pub mod symmetry;

use crate::math::{Matrix, Sym};
use crate::particles::Particles;
use symmetry::Plane;

/// A boundary that adds ghosts: it may first move owned particles that crossed it back
/// (fold back), then appends its ghosts to `p` and records them in `ghosts`.
pub trait GhostSource<const D: usize> {
    /// Whether the source adds anything at all: an inactive source is skipped, and its
    /// ghosts' start is reported as `usize::MAX` (see `fill`).
    fn is_active(&self) -> bool;

    /// Fold back the owned particles (`0..n_owned`) that crossed the boundary, then append
    /// the ghosts of every particle (owned, or a ghost of a source before) within `range`
    /// of it, recording each in `ghosts`.
    fn fill(&self, p: &mut Particles<D>, n_owned: usize, range: f64, ghosts: &mut GhostRange<D>);
}

/// Clear the ghost range and fill it from `sources`, in their order. Returns, per source,
/// the index of its first ghost (`usize::MAX` for a source that is not active). `p` holds
/// exactly `n_owned` particles on entry.
pub fn fill<const D: usize, const K: usize>(
    sources: [&dyn GhostSource<D>; K],
    p: &mut Particles<D>,
    n_owned: usize,
    range: f64,
    ghosts: &mut GhostRange<D>,
) -> [usize; K] {
    ghosts.clear();
    let mut starts = [usize::MAX; K];
    for (source, start) in sources.iter().zip(starts.iter_mut()) {
        if source.is_active() {
            *start = p.len();
            source.fill(p, n_owned, range, ghosts);
        }
    }
    starts
}

/// The ghosts of the current evaluation: per ghost (index n_owned + g), the owned particle
/// it images and the combined reflection that maps that particle onto it.
#[derive(Debug, Clone, Default)]
pub struct GhostRange<const D: usize> {
    source: Vec<u32>,
    map: Vec<Matrix<D>>,
}

impl<const D: usize> GhostRange<D> {
    /// Number of ghosts of the current evaluation.
    pub fn len(&self) -> usize {
        self.source.len()
    }

    pub fn is_empty(&self) -> bool {
        self.source.is_empty()
    }

    /// Forget the ghosts of the last evaluation (the caller truncates the particles).
    pub fn clear(&mut self) {
        self.source.clear();
        self.map.clear();
    }

    /// Append the mirror image across `pl` of every particle (owned or ghost) within
    /// `range` of it for which `keep(p, i)` holds.
    pub fn mirror_across(
        &mut self,
        p: &mut Particles<D>,
        n_owned: usize,
        range: f64,
        pl: &Plane<D>,
        keep: impl Fn(&Particles<D>, usize) -> bool,
    ) {
        let r = pl.reflection();
        let current = p.len();
        for i in 0..current {
            let d = pl.distance(&p.x[i]);
            if d < range && d >= 0.0 && keep(p, i) {
                let (src, prev) = if i < n_owned {
                    (i as u32, crate::math::identity::<D>())
                } else {
                    (self.source[i - n_owned], self.map[i - n_owned])
                };
                // The image of a ghost is its source mapped by r * prev; mirroring
                // particle i (already mapped by prev) by r gives the same thing.
                p.push_image(i, &r, &pl.point);
                self.source.push(src);
                self.map.push(mat_mul(&r, &prev));
            }
        }
    }

    /// Copy the scalars that change between the fill and pass 2 (density after summation,
    /// pressure and sound speed after the EOS) from each ghost's source.
    pub fn sync_scalars(&self, p: &mut Particles<D>, n_owned: usize) {
        for (g, &s) in self.source.iter().enumerate() {
            let (i, s) = (n_owned + g, s as usize);
            p.rho[i] = p.rho[s];
            p.pressure[i] = p.pressure[s];
            p.sound_speed[i] = p.sound_speed[s];
            p.damage[i] = p.damage[s];
        }
    }

    /// Extend a per-owned-particle tensor field to the ghosts: M' = R M R^T.
    pub fn mirror_matrices(&self, m: &mut Vec<Matrix<D>>, n_owned: usize) {
        m.truncate(n_owned);
        for (g, &s) in self.source.iter().enumerate() {
            let r = &self.map[g];
            let src = m[s as usize];
            let mut out = [[0.0; D]; D];
            for a in 0..D {
                for b in 0..D {
                    let mut t = 0.0;
                    for c in 0..D {
                        for d in 0..D {
                            t += r[a][c] * src[c][d] * r[b][d];
                        }
                    }
                    out[a][b] = t;
                }
            }
            m.push(out);
        }
    }

    /// As `mirror_matrices`, for a symmetric field kept as [xx, yy, zz, xy, yz, zx] (the
    /// gradient correction): mirrored as the stress is (`particles::rotate_sym6`).
    pub fn mirror_symmetric(&self, m: &mut Vec<Sym>, n_owned: usize) {
        m.truncate(n_owned);
        for (g, &s) in self.source.iter().enumerate() {
            let out = crate::particles::rotate_sym6(&m[s as usize], &self.map[g]);
            m.push(out);
        }
    }
}

fn mat_mul<const D: usize>(a: &Matrix<D>, b: &Matrix<D>) -> Matrix<D> {
    let mut m = [[0.0; D]; D];
    for i in 0..D {
        for j in 0..D {
            for k in 0..D {
                m[i][j] += a[i][k] * b[k][j];
            }
        }
    }
    m
}
