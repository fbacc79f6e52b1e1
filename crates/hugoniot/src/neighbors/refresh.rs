//! Which neighbour lists must be searched again, particle by particle
//! (`NeighborList::refresh`).
//!
//! A list searched at some step holds the pairs within the support plus a margin q there.
//! Write the gap of a pair as g_ij = |x_ij| - SUPPORT h_ij: the list holds j when g_ij < q
//! at its search, and the passes need j while g_ij < 0. A j the list does not hold can only
//! have become needed if g_ij fell by more than q since the search. Take the last step at
//! whose start g_ij was still at least q: at the end of it and of every later step the pair
//! was within SUPPORT h_max + q, so the two lay in neighbouring cells of a grid of that edge.
//! In one step g_ij falls by at most |dx_i - dx_j| + SUPPORT (dh_i + dh_j)/2, with dx and
//! dh the step's displacement and growth of h. Both particles lie in the 3^D cells around
//! i's, so that is at most the diagonal of the box that bounds the displacements there
//! plus SUPPORT times their largest growth of h. `Local::advance` adds that bound to each
//! particle's sum at every step; while the sum stays within q, every pair now within the
//! support is in the list.
//!
//! In a body that moves as a whole, or is at rest, the bound is 0: only the lists where the
//! material deforms are searched again. impact-3d refreshes 1-3% of its lists a step (the
//! shocked region and the contact), where the velocities are too spread for a Verlet skin
//! of the whole body to last.

use crate::kernel::SUPPORT;
use rayon::prelude::*;

/// Lists whose sum is within this share of the margin still serve: the bound is a sum of
/// rounded terms, the distance test of the search rounds too.
const ROUNDING: f64 = 1e-9;

/// The displacements and the largest growth of h of the particles in one coarse cell, or,
/// after `Local::advance`'s union, in the 3^D cells around it.
#[derive(Debug, Clone, Copy)]
struct CellBox {
    lo: [f64; 3],
    hi: [f64; 3],
    grow: f64,
}

impl CellBox {
    const EMPTY: CellBox = CellBox {
        lo: [f64::INFINITY; 3],
        hi: [f64::NEG_INFINITY; 3],
        grow: 0.0,
    };

    #[inline]
    fn union(a: &CellBox, b: &CellBox) -> CellBox {
        CellBox {
            lo: std::array::from_fn(|k| a.lo[k].min(b.lo[k])),
            hi: std::array::from_fn(|k| a.hi[k].max(b.hi[k])),
            grow: a.grow.max(b.grow),
        }
    }

    /// How much closer two particles of the box can have come in the step.
    #[inline]
    fn bound<const D: usize>(&self) -> f64 {
        let mut d2 = 0.0;
        for k in 0..D {
            let w = (self.hi[k] - self.lo[k]).max(0.0);
            d2 += w * w;
        }
        d2.sqrt() + SUPPORT * self.grow.max(0.0)
    }
}

/// What `NeighborList::refresh` keeps between steps.
#[derive(Debug, Default)]
pub(super) struct Local {
    /// The lists' margin beyond the support (a length), fixed from one full search to the
    /// next.
    pub margin: f64,
    /// Per particle, the sum of the bounds since its list was searched.
    pub moved: Vec<f64>,
    /// Positions (D a particle) and h at the last update.
    pub x_prev: Vec<f64>,
    pub h_prev: Vec<f64>,
    /// The coarse cells (scratch of `advance`).
    boxes: Vec<CellBox>,
    /// One buffer a worker thread, for the blocks of lists searched again
    /// (`NeighborList::search_stale`): sized at each search of every list, so that the
    /// steps between allocate nothing.
    pub spares: Vec<std::sync::Mutex<Vec<u32>>>,
}

impl Clone for Local {
    /// The state, with spare buffers of the same number and room.
    fn clone(&self) -> Self {
        let spares = self
            .spares
            .iter()
            .map(|m| {
                let cap = m.lock().map_or(0, |v| v.capacity());
                std::sync::Mutex::new(Vec::with_capacity(cap))
            })
            .collect();
        Local {
            margin: self.margin,
            moved: self.moved.clone(),
            x_prev: self.x_prev.clone(),
            h_prev: self.h_prev.clone(),
            boxes: Vec::new(),
            spares,
        }
    }
}

impl Local {
    /// A fresh state after a full search at (x, h) with `margin`.
    pub fn restart<const D: usize>(&mut self, x: &[[f64; D]], h: &[f64], margin: f64) {
        self.margin = margin;
        self.moved.clear();
        self.moved.resize(x.len(), 0.0);
        self.x_prev.clear();
        self.x_prev.extend(x.iter().flatten());
        self.h_prev.clear();
        self.h_prev.extend_from_slice(h);
        // The cells' room now, so that the steps until the next search of every list
        // allocate nothing.
        if let Some((.., total)) = self.coarse(x, h) {
            let room = total + total / 8;
            self.boxes.reserve(room.saturating_sub(self.boxes.len()));
        }
    }

    /// One spare buffer for each worker thread, each with room for `len` entries.
    pub fn size_spares(&mut self, len: usize) {
        let threads = rayon::current_num_threads().max(1);
        self.spares.resize_with(threads, Default::default);
        for s in &mut self.spares {
            let s = s.get_mut().unwrap_or_else(|e| e.into_inner());
            s.reserve(len.saturating_sub(s.len()));
        }
    }

    /// Forget the sums (the lists were found otherwise), keeping the buffers: the next
    /// `refresh` searches every list.
    pub fn forget(&mut self) {
        self.moved.clear();
    }

    /// Whether the state is that of n particles in D dimensions.
    pub fn fits<const D: usize>(&self, n: usize) -> bool {
        self.moved.len() == n && self.x_prev.len() == D * n && self.h_prev.len() == n
    }

    /// Whether particle i's list must be searched again.
    #[inline]
    pub fn stale(&self, i: usize) -> bool {
        self.moved[i] > self.margin * (1.0 - ROUNDING)
    }

    /// Clear the sums of the stale lists (searched again).
    pub fn clear_stale(&mut self) {
        let threshold = self.margin * (1.0 - ROUNDING);
        self.moved
            .par_iter_mut()
            .with_min_len(crate::parallel::LIGHT)
            .for_each(|m| {
                if *m > threshold {
                    *m = 0.0;
                }
            });
    }

    /// The coarse grid of `advance` at (x, h): the lower corner of the particles' box, the
    /// edge SUPPORT h_max + margin, the cells along each axis and in all; None where it
    /// would have more than 4 cells a particle (plus 65 536) or is not finite.
    #[allow(clippy::type_complexity)]
    fn coarse<const D: usize>(
        &self,
        x: &[[f64; D]],
        h: &[f64],
    ) -> Option<([f64; D], f64, [usize; D], usize)> {
        let n = x.len();
        let h_max = h.par_iter().cloned().reduce(|| 0.0, f64::max);
        let edge = SUPPORT * h_max + self.margin;
        let (lo, hi) = x
            .par_iter()
            .with_min_len(crate::parallel::LIGHT)
            .fold(
                || ([f64::INFINITY; D], [f64::NEG_INFINITY; D]),
                |(lo, hi), p| {
                    (
                        std::array::from_fn(|k| lo[k].min(p[k])),
                        std::array::from_fn(|k| hi[k].max(p[k])),
                    )
                },
            )
            .reduce(
                || ([f64::INFINITY; D], [f64::NEG_INFINITY; D]),
                |a, b| {
                    (
                        std::array::from_fn(|k| a.0[k].min(b.0[k])),
                        std::array::from_fn(|k| a.1[k].max(b.1[k])),
                    )
                },
            );
        if !(edge.is_finite() && edge > 0.0) {
            return None;
        }
        let limit = 4 * n + 65_536;
        let mut dims = [1usize; D];
        let mut total = 1usize;
        for k in 0..D {
            let d = ((hi[k] - lo[k]) / edge).floor() + 1.0;
            if !(d.is_finite() && d >= 1.0 && d <= limit as f64) {
                return None;
            }
            dims[k] = d as usize;
            total = total.saturating_mul(dims[k]);
        }
        if total > limit {
            return None;
        }
        Some((lo, edge, dims, total))
    }

    /// Add the bound of the step from the last update's positions and h to these (x, h),
    /// which become the last. Returns how many lists are now stale, or None where the
    /// coarse grid would have too many cells (a sparse cloud) or a displacement is not
    /// finite: the caller then searches every list.
    pub fn advance<const D: usize>(&mut self, x: &[[f64; D]], h: &[f64]) -> Option<usize> {
        let n = x.len();
        if n == 0 || !self.fits::<D>(n) || D > 3 {
            return None;
        }
        let Some((lo, edge, dims, total)) = self.coarse(x, h) else {
            return None;
        };
        let cell_of = |p: &[f64; D]| -> usize {
            let mut c = 0;
            let mut stride = 1;
            for k in 0..D {
                // (Within the box, so at least 0; the top face goes to the last cell.)
                let t = (((p[k] - lo[k]) / edge) as usize).min(dims[k] - 1);
                c += t * stride;
                stride *= dims[k];
            }
            c
        };
        // Each cell's box: one pass in particle order (a few ns a particle).
        self.boxes.clear();
        if self.boxes.capacity() < total {
            // (Room for the box of the particles to grow a little.)
            self.boxes.reserve(total + total / 8);
        }
        self.boxes.resize(total, CellBox::EMPTY);
        let mut finite = true;
        for (i, p) in x.iter().enumerate() {
            let b = &mut self.boxes[cell_of(p)];
            for k in 0..D {
                let d = p[k] - self.x_prev[D * i + k];
                finite &= d.is_finite();
                b.lo[k] = b.lo[k].min(d);
                b.hi[k] = b.hi[k].max(d);
            }
            let g = h[i] - self.h_prev[i];
            finite &= g.is_finite();
            b.grow = b.grow.max(g);
        }
        if !finite {
            return None;
        }
        // The union over the 3^D cells around each, one axis after the other: along axis
        // k, each line of cells in place, keeping the two boxes it overwrites.
        let mut stride = 1;
        for &len in &dims {
            let slab = stride * len;
            self.boxes.par_chunks_mut(slab).for_each(|s| {
                for a in 0..stride {
                    let mut left = CellBox::EMPTY;
                    let mut cur = s[a];
                    for t in 0..len {
                        let right = if t + 1 < len {
                            s[a + stride * (t + 1)]
                        } else {
                            CellBox::EMPTY
                        };
                        s[a + stride * t] = CellBox::union(&CellBox::union(&left, &cur), &right);
                        left = cur;
                        cur = right;
                    }
                }
            });
            stride = slab;
        }
        let boxes = &self.boxes;
        let threshold = self.margin * (1.0 - ROUNDING);
        let stale = self
            .moved
            .par_iter_mut()
            .zip(x.par_iter())
            .with_min_len(crate::parallel::LIGHT)
            .map(|(m, p)| {
                *m += boxes[cell_of(p)].bound::<D>();
                (*m > threshold) as usize
            })
            .sum();
        self.x_prev
            .par_chunks_mut(D)
            .zip(x.par_iter())
            .with_min_len(crate::parallel::LIGHT)
            .for_each(|(q, p)| q.copy_from_slice(p));
        self.h_prev.copy_from_slice(h);
        Some(stale)
    }
}
