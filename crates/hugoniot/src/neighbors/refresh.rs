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

/// Particles a piece of `Local::advance`'s box loop (in particle order).
const RUN: usize = 4096;

/// The nearest f32 at or above v (the bounds are kept in f32 to save memory, always
/// rounded outward).
#[inline]
fn up(v: f64) -> f32 {
    let f = v as f32;
    if (f as f64) < v {
        f.next_up()
    } else {
        f
    }
}

/// The nearest f32 at or below v.
#[inline]
fn down(v: f64) -> f32 {
    let f = v as f32;
    if (f as f64) > v {
        f.next_down()
    } else {
        f
    }
}

/// `key(up(v))` without a branch (the rounding's direction is a coin toss, a branch on it
/// mispredicts half the time): up(v) is v as f32 or the next f32 above it, the next key.
#[inline]
fn key_up(v: f64) -> u32 {
    let f = v as f32;
    key(f).wrapping_add(((f as f64) < v) as u32)
}

/// `key(down(v))` without a branch.
#[inline]
fn key_down(v: f64) -> u32 {
    let f = v as f32;
    key(f).wrapping_sub(((f as f64) > v) as u32)
}

/// An f32 as a u32 in the same order (for the minima and maxima of `advance`).
#[inline]
const fn key(f: f32) -> u32 {
    let b = f.to_bits();
    if b & 0x8000_0000 != 0 {
        !b
    } else {
        b | 0x8000_0000
    }
}

/// The f32 of a `key`.
#[inline]
fn value(k: u32) -> f32 {
    f32::from_bits(if k & 0x8000_0000 != 0 {
        k & 0x7fff_ffff
    } else {
        !k
    })
}

/// The displacements and the largest growth of h of the particles in one coarse cell, or,
/// after `Local::advance`'s union, in the 3^D cells around it: in f32 rounded outward, as
/// `key`s: the lowest displacement along each axis, the highest, the largest growth.
type CellBox = [u32; 7];

const EMPTY: CellBox = {
    let (lo, hi) = (key(f32::INFINITY), key(f32::NEG_INFINITY));
    // (The growth starts from 0: only a growth adds to the bound.)
    [lo, lo, lo, hi, hi, hi, key(0.0)]
};

#[inline]
fn union(a: &CellBox, b: &CellBox) -> CellBox {
    std::array::from_fn(|k| {
        if k < 3 {
            a[k].min(b[k])
        } else {
            a[k].max(b[k])
        }
    })
}

/// How much closer two particles of the box can have come in the step.
#[inline]
fn bound<const D: usize>(b: &CellBox) -> f64 {
    let mut d2 = 0.0;
    for k in 0..D {
        let w = (value(b[3 + k]) as f64 - value(b[k]) as f64).max(0.0);
        d2 += w * w;
    }
    d2.sqrt() + SUPPORT * (value(b[6]) as f64).max(0.0)
}

/// What `NeighborList::refresh` keeps between steps.
#[derive(Debug, Default)]
pub(super) struct Local {
    /// The lists' margin beyond the support (a length), fixed from one full search to the
    /// next.
    pub margin: f64,
    /// Per particle, the sum of the bounds since its list was searched (rounded up to
    /// f32).
    pub moved: Vec<f32>,
    /// Positions (D a particle, rounded to the nearest f32: `advance` adds what that
    /// rounding can hide to its bound) and h (rounded down to f32, so that a growth is
    /// never underestimated) at the last update.
    pub x_prev: Vec<f32>,
    pub h_prev: Vec<f32>,
    /// The coarse cells' boxes (scratch of `advance`), one table a worker thread: each
    /// thread fills its own, and the first becomes the union of all.
    boxes: Vec<std::sync::Mutex<Vec<CellBox>>>,
    /// Scratch of `advance`: each particle's coarse cell, and each cell's bound.
    cells: Vec<u32>,
    bounds: Vec<f64>,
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
            cells: Vec::new(),
            bounds: Vec::new(),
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
        self.x_prev.extend(x.iter().flatten().map(|&v| v as f32));
        self.h_prev.clear();
        self.h_prev.extend(h.iter().map(|&v| down(v)));
        // The cells' room now, so that the steps until the next search of every list
        // allocate nothing.
        let threads = rayon::current_num_threads().max(1);
        self.boxes.resize_with(threads, Default::default);
        if let Some((.., total)) = self.coarse(x, h) {
            let room = total + total / 8;
            for b in &mut self.boxes {
                let b = b.get_mut().unwrap_or_else(|e| e.into_inner());
                b.reserve(room.saturating_sub(b.len()));
            }
            self.bounds.reserve(room.saturating_sub(self.bounds.len()));
        }
        self.cells.reserve(x.len().saturating_sub(self.cells.len()));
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

    /// The sum above which a list is stale.
    #[inline]
    fn threshold(&self) -> f64 {
        self.margin * (1.0 - ROUNDING)
    }

    /// Whether particle i's list must be searched again.
    #[inline]
    pub fn stale(&self, i: usize) -> bool {
        self.moved[i] as f64 > self.threshold()
    }

    /// Clear the sums of the stale lists (searched again).
    pub fn clear_stale(&mut self) {
        let threshold = self.threshold();
        self.moved
            .par_iter_mut()
            .with_min_len(crate::parallel::LIGHT)
            .for_each(|m| {
                if *m as f64 > threshold {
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
        let h_max = crate::math::largest(h);
        let edge = SUPPORT * h_max + self.margin;
        let (lo, hi) =
            crate::math::bounds(x.par_iter().with_min_len(crate::parallel::LIGHT).copied());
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
        let (lo, edge, dims, total) = self.coarse(x, h)?;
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
        // Each particle's cell first, kept for the sums below.
        u32::try_from(total).ok()?;
        self.cells.clear();
        self.cells.resize(n, 0);
        self.cells
            .par_iter_mut()
            .zip(x.par_iter())
            .with_min_len(crate::parallel::LIGHT)
            .for_each(|(c, p)| *c = cell_of(p) as u32);
        // Each cell's box, in pieces of consecutive particles: each piece into the table of
        // the thread that runs it (no atomic operations), the tables merged after. Minima
        // and maxima do not depend on the order, so no box depends on the threads.
        let threads = rayon::current_num_threads().max(1);
        self.boxes.resize_with(threads, Default::default);
        self.boxes.par_iter_mut().for_each(|t| {
            let t = t.get_mut().unwrap_or_else(|e| e.into_inner());
            t.clear();
            if t.capacity() < total {
                // (Room for the box of the particles to grow a little.)
                t.reserve(total + total / 8);
            }
            t.resize(total, EMPTY);
        });
        let (cells, tables) = (&self.cells, &self.boxes);
        let (x_prev, h_prev) = (&self.x_prev, &self.h_prev);
        let (finite, largest) = cells
            .par_chunks(RUN)
            .enumerate()
            .map(|(piece, cs)| {
                let slot = rayon::current_thread_index().unwrap_or(0) % tables.len();
                let mut table = tables[slot].lock().unwrap_or_else(|e| e.into_inner());
                let mut finite = true;
                let mut largest = 0.0f32;
                for (o, &c) in cs.iter().enumerate() {
                    let i = piece * RUN + o;
                    let b = &mut table[c as usize];
                    let (p, q) = (&x[i], &x_prev[D * i..D * i + D]);
                    for k in 0..D {
                        largest = largest.max(q[k].abs());
                        let d = p[k] - q[k] as f64;
                        finite &= d.is_finite();
                        b[k] = b[k].min(key_down(d));
                        b[3 + k] = b[3 + k].max(key_up(d));
                    }
                    let g = h[i] - h_prev[i] as f64;
                    finite &= g.is_finite();
                    b[6] = b[6].max(key_up(g));
                }
                (finite, largest)
            })
            .reduce(|| (true, 0.0), |a, b| (a.0 && b.0, a.1.max(b.1)));
        if !finite {
            return None;
        }
        let (first, rest) = self.boxes.split_first_mut()?;
        let boxes = first.get_mut().unwrap_or_else(|e| e.into_inner());
        for other in rest {
            let other = other.get_mut().unwrap_or_else(|e| e.into_inner());
            boxes
                .par_iter_mut()
                .zip(other.par_iter())
                .with_min_len(crate::parallel::LIGHT)
                .for_each(|(b, o)| *b = union(b, o));
        }
        // The union over the 3^D cells around each, one axis after the other: along axis
        // k, each line of cells in place, keeping the two boxes it overwrites.
        let mut stride = 1;
        for &len in &dims {
            let slab = stride * len;
            boxes.par_chunks_mut(slab).for_each(|s| {
                for a in 0..stride {
                    let mut left = EMPTY;
                    let mut cur = s[a];
                    for t in 0..len {
                        let right = if t + 1 < len {
                            s[a + stride * (t + 1)]
                        } else {
                            EMPTY
                        };
                        s[a + stride * t] = union(&union(&left, &cur), &right);
                        left = cur;
                        cur = right;
                    }
                }
            });
            stride = slab;
        }
        // The stored positions are within 2^-24 of their size of the true ones, and the
        // displacements are rounded once more: the bound of any pair grows by twice that
        // over the D axes.
        let hidden =
            2.0 * (D as f64).sqrt() * largest as f64 * (f64::powi(2.0, -23) + f64::EPSILON);
        // Each cell's bound once (the same for all its particles), then each particle's sum.
        let boxes: &[CellBox] = boxes;
        self.bounds.clear();
        self.bounds.par_extend(
            boxes
                .par_iter()
                .with_min_len(crate::parallel::LIGHT)
                .map(bound::<D>),
        );
        let (bounds, cells) = (&self.bounds, &self.cells);
        let threshold = self.threshold();
        let stale = self
            .moved
            .par_iter_mut()
            .zip(cells.par_iter())
            .with_min_len(crate::parallel::LIGHT)
            .map(|(m, &c)| {
                *m = up(*m as f64 + bounds[c as usize] + hidden);
                (*m as f64 > threshold) as usize
            })
            .sum();
        self.x_prev
            .par_chunks_mut(D)
            .zip(x.par_iter())
            .with_min_len(crate::parallel::LIGHT)
            .for_each(|(q, p)| {
                for (a, &b) in q.iter_mut().zip(p) {
                    *a = b as f32;
                }
            });
        self.h_prev
            .par_iter_mut()
            .zip(h.par_iter())
            .with_min_len(crate::parallel::LIGHT)
            .for_each(|(q, &v)| *q = down(v));
        Some(stale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_keep_the_order_of_the_floats_and_give_them_back() {
        let v = [
            f32::NEG_INFINITY,
            -3.0e38,
            -1.5,
            -1e-40,
            -0.0,
            0.0,
            1e-40,
            2.5e-7,
            1.0,
            3.0e38,
            f32::INFINITY,
        ];
        for w in v.windows(2) {
            assert!(key(w[0]) < key(w[1]), "{} {}", w[0], w[1]);
        }
        for &f in &v {
            assert_eq!(value(key(f)).to_bits(), f.to_bits());
        }
    }

    #[test]
    fn branch_free_keys_are_the_keys_of_the_outward_roundings() {
        let mut v = vec![
            0.0f64,
            -0.0,
            1e-300,
            -1e-300,
            1e-45,
            -1e-45,
            f32::MIN_POSITIVE as f64,
            f32::MAX as f64,
            -(f32::MAX as f64),
            f32::MAX as f64 * (1.0 + 1e-9),
            -(f32::MAX as f64) * (1.0 + 1e-9),
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.1,
            -0.1,
            1.0,
            -1.0,
        ];
        let mut uniform = crate::math::uniform(0x2545_f491_4f6c_dd1d);
        for _ in 0..100_000 {
            let (u, s) = (uniform(), uniform());
            // Magnitudes from 1e-50 to 1e50, both signs, and f32 values themselves.
            let x = 10f64.powf(100.0 * u - 50.0) * if s < 0.5 { -1.0 } else { 1.0 };
            v.push(x);
            v.push(x as f32 as f64);
        }
        for &x in &v {
            assert_eq!(key_up(x), key(up(x)), "{x:e}");
            assert_eq!(key_down(x), key(down(x)), "{x:e}");
        }
    }

    #[test]
    fn rounding_outward_brackets_the_value() {
        for &v in &[0.1f64, -0.1, 1.0 / 3.0, -7.0e-9, 1.0, 0.0] {
            assert!((down(v) as f64) <= v && v <= up(v) as f64, "{v}");
            assert!(up(v) as f64 - down(v) as f64 <= 2.0 * f32::EPSILON as f64 * v.abs());
        }
    }
}
