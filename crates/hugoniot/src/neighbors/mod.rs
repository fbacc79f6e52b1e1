//! Neighbour search: a cell list over cells of edge 2 h_max, and the per-particle
//! neighbour lists (compressed rows) that both SPH passes read.
//!
//! j is a neighbour of i when |x_i - x_j| < 2 h_ij with h_ij = (h_i + h_j)/2, j != i. The
//! criterion is symmetric, so the lists are too. Lists are built in parallel, one
//! particle at a time, in a fixed order (by cell, then index): any thread count gives
//! the same lists.

use crate::kernel::SUPPORT;
use rayon::prelude::*;

/// Particles sorted into cells of edge `cell` (sorted keys; a cell's members are found
/// by binary search, so far-flung particles cost nothing).
pub struct CellGrid<const D: usize> {
    origin: [f64; D],
    cell: f64,
    dims: [u64; D],
    /// A query covers the cells within `reach` of its own along each axis.
    reach: i64,
    /// (cell key, particle index), sorted (empty when the dense table is used).
    entries: Vec<(u64, u32)>,
    /// Dense table, when the box has few enough cells: the particles of cell k are
    /// `members[start[k]..start[k + 1]]`, in increasing index.
    start: Vec<u32>,
    members: Vec<u32>,
}

impl<const D: usize> CellGrid<D> {
    /// Bin `x` into cells of edge `cell` (> 0); a query visits the 3^D cells around it.
    pub fn new(x: &[[f64; D]], cell: f64) -> Self {
        Self::with_reach(x, cell, 1)
    }

    /// As `new`, but a query visits the (2 reach + 1)^D cells around it: with cells of
    /// half the search radius and reach 2, the candidates fill 5^3 half-cells, (5/6)^3 =
    /// 58% of the volume of 3^3 whole cells.
    pub fn with_reach(x: &[[f64; D]], cell: f64, reach: usize) -> Self {
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for p in x {
            for k in 0..D {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if x.is_empty() {
            lo = [0.0; D];
            hi = [0.0; D];
        }
        let mut dims = [1u64; D];
        for k in 0..D {
            // Two spare cells so a query just outside the box stays in range.
            dims[k] = (((hi[k] - lo[k]) / cell).floor() as u64)
                .saturating_add(3)
                .min(1 << 20);
            lo[k] -= cell;
        }
        let mut grid = CellGrid {
            origin: lo,
            cell,
            dims,
            reach: reach.max(1) as i64,
            entries: Vec::new(),
            start: Vec::new(),
            members: Vec::new(),
        };
        let keys: Vec<u64> = x.par_iter().map(|p| grid.key(&grid.coords(p))).collect();
        let cells = dims
            .iter()
            .try_fold(1u64, |a, &d| a.checked_mul(d))
            .unwrap_or(u64::MAX);
        if cells <= 4 * x.len() as u64 + 4096 {
            // A counting sort: O(N), and a cell's members come out in index order, which
            // is the order the sorted entries give.
            let mut start = vec![0u32; cells as usize + 1];
            for &k in &keys {
                start[k as usize + 1] += 1;
            }
            for k in 1..start.len() {
                start[k] += start[k - 1];
            }
            let mut fill = start.clone();
            let mut members = vec![0u32; x.len()];
            for (i, &k) in keys.iter().enumerate() {
                let slot = &mut fill[k as usize];
                members[*slot as usize] = i as u32;
                *slot += 1;
            }
            grid.start = start;
            grid.members = members;
        } else {
            // A sparse box (say, a splash spread far): sorted keys, found by binary search.
            let mut entries: Vec<(u64, u32)> = keys
                .into_iter()
                .enumerate()
                .map(|(i, k)| (k, i as u32))
                .collect();
            entries.par_sort_unstable();
            grid.entries = entries;
        }
        grid
    }

    #[inline]
    fn coords(&self, p: &[f64; D]) -> [i64; D] {
        let mut c = [0i64; D];
        for k in 0..D {
            // Truncation is the floor for v >= 0 (and `floor` is a library call without
            // SSE4.1); NaN and below-zero go to cell 0.
            let v = (p[k] - self.origin[k]) / self.cell;
            c[k] = (v.max(0.0) as i64).min(self.dims[k] as i64 - 1);
        }
        c
    }

    #[inline]
    fn key(&self, c: &[i64; D]) -> u64 {
        let mut key = 0u64;
        for k in (0..D).rev() {
            key = key * self.dims[k] + c[k] as u64;
        }
        key
    }

    /// Call `f(j)` for every particle in the cells within `reach` of `p`'s cell (candidates;
    /// the caller checks the distance). Order: by cell key, then particle index. The cells
    /// of one row along the first axis have consecutive keys, so a row is one range.
    #[inline]
    pub fn for_each_candidate(&self, p: &[f64; D], mut f: impl FnMut(usize)) {
        let c = self.coords(p);
        let r = self.reach;
        let side = (2 * r + 1) as usize;
        let rows = side.pow(D as u32 - 1);
        let x_lo = (c[0] - r).max(0);
        let x_hi = (c[0] + r).min(self.dims[0] as i64 - 1);
        for n in 0..rows {
            let mut cc = c;
            let mut m = n;
            let mut ok = true;
            // The last axis varies slowest, so keys come out in increasing order.
            for k in 1..D {
                cc[k] = c[k] + (m % side) as i64 - r;
                m /= side;
                if cc[k] < 0 || cc[k] >= self.dims[k] as i64 {
                    ok = false;
                }
            }
            if !ok {
                continue;
            }
            cc[0] = x_lo;
            let key_lo = self.key(&cc);
            let key_hi = key_lo + (x_hi - x_lo) as u64;
            if !self.start.is_empty() {
                let (a, b) = (
                    self.start[key_lo as usize] as usize,
                    self.start[key_hi as usize + 1] as usize,
                );
                for &j in &self.members[a..b] {
                    f(j as usize);
                }
            } else {
                let start = self.entries.partition_point(|e| e.0 < key_lo);
                for e in &self.entries[start..] {
                    if e.0 > key_hi {
                        break;
                    }
                    f(e.1 as usize);
                }
            }
        }
    }
}

/// Particles per block of the neighbour lists.
const BLOCK: usize = 512;

/// Neighbour lists, block by block: the lists of particles `b BLOCK .. (b + 1) BLOCK` lie
/// back to back in `blocks[b]`, and particle i's list starts at `starts[i + i / BLOCK]` of
/// its block and ends where the next entry says (each block has one closing entry). A
/// rebuild reuses every buffer, so the step loop does not allocate here once the lists
/// have grown to their size.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NeighborList {
    blocks: Vec<Vec<u32>>,
    starts: Vec<u32>,
    n: usize,
}

impl NeighborList {
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        let b = i / BLOCK;
        let k = i + b;
        &self.blocks[b][self.starts[k] as usize..self.starts[k + 1] as usize]
    }

    /// Number of particles with a list.
    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    pub fn total_pairs(&self) -> usize {
        self.blocks.iter().map(|b| b.len()).sum()
    }

    /// Build the lists for the first `n_query` particles of `x` (owned particles; the rest,
    /// if any, are ghosts that are searched but get no list).
    pub fn build<const D: usize>(x: &[[f64; D]], h: &[f64], n_query: usize) -> Self {
        let mut nl = NeighborList::default();
        nl.rebuild(x, h, n_query);
        nl
    }

    /// As `build`, into the buffers of the last build. Blocks are filled in parallel, each
    /// in particle order: the lists do not depend on the thread count.
    pub fn rebuild<const D: usize>(&mut self, x: &[[f64; D]], h: &[f64], n_query: usize) {
        let h_max = h.iter().cloned().fold(0.0f64, f64::max);
        let cell = (0.5 * SUPPORT * h_max).max(f64::MIN_POSITIVE);
        let grid = CellGrid::with_reach(x, cell, 2);
        let nblocks = n_query.div_ceil(BLOCK);
        self.n = n_query;
        self.blocks.resize_with(nblocks, Vec::new);
        self.starts.resize(n_query + nblocks, 0);
        self.blocks
            .par_iter_mut()
            .zip(self.starts.par_chunks_mut(BLOCK + 1))
            .enumerate()
            .for_each(|(b, (idx, starts))| {
                idx.clear();
                let first = b * BLOCK;
                let last = ((b + 1) * BLOCK).min(n_query);
                for i in first..last {
                    starts[i - first] = idx.len() as u32;
                    let xi = x[i];
                    let hi = h[i];
                    // No pair is farther than this: most candidates are turned away on
                    // the distance alone, before h_j is read.
                    let reach = SUPPORT * 0.5 * (hi + h_max);
                    let reach2 = reach * reach;
                    grid.for_each_candidate(&xi, |j| {
                        let r2 = dist2(&xi, &x[j]);
                        if r2 < reach2 && j != i {
                            let support = SUPPORT * 0.5 * (hi + h[j]);
                            if r2 < support * support {
                                idx.push(j as u32);
                            }
                        }
                    });
                }
                starts[last - first] = idx.len() as u32;
            });
    }

    /// Lists given whole (sorted or not), in the same layout.
    pub fn from_lists(lists: &[Vec<u32>]) -> Self {
        let n = lists.len();
        let nblocks = n.div_ceil(BLOCK);
        let mut nl = NeighborList {
            blocks: vec![Vec::new(); nblocks],
            starts: Vec::with_capacity(n + nblocks),
            n,
        };
        for (b, chunk) in lists.chunks(BLOCK).enumerate() {
            for l in chunk {
                nl.starts.push(nl.blocks[b].len() as u32);
                nl.blocks[b].extend_from_slice(l);
            }
            nl.starts.push(nl.blocks[b].len() as u32);
        }
        nl
    }

    /// The obvious O(N^2) search, the reference the cell list is tested against.
    pub fn brute_force<const D: usize>(x: &[[f64; D]], h: &[f64], n_query: usize) -> Self {
        let lists: Vec<Vec<u32>> = (0..n_query)
            .map(|i| {
                (0..x.len())
                    .filter(|&j| {
                        let s = SUPPORT * 0.5 * (h[i] + h[j]);
                        j != i && dist2(&x[i], &x[j]) < s * s
                    })
                    .map(|j| j as u32)
                    .collect()
            })
            .collect();
        Self::from_lists(&lists)
    }
}

#[inline(always)]
fn dist2<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    let mut s = 0.0;
    for k in 0..D {
        let d = a[k] - b[k];
        s += d * d;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pseudo_random(n: usize, seed: u64) -> impl Iterator<Item = f64> {
        let mut s = seed;
        (0..n).map(move |_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        })
    }

    fn check<const D: usize>() {
        let n = 600;
        let mut r = pseudo_random(n * (D + 1), 7 + D as u64);
        let x: Vec<[f64; D]> = (0..n)
            .map(|_| std::array::from_fn(|_| r.next().unwrap()))
            .collect();
        let h: Vec<f64> = (0..n).map(|_| 0.03 + 0.04 * r.next().unwrap()).collect();
        let fast = NeighborList::build(&x, &h, n);
        let slow = NeighborList::brute_force(&x, &h, n);
        for i in 0..n {
            let mut a = fast.of(i).to_vec();
            a.sort_unstable();
            assert_eq!(a, slow.of(i), "particle {i} in {D}D");
        }
        // Symmetry: j in N(i) <=> i in N(j).
        for i in 0..n {
            for &j in fast.of(i) {
                assert!(fast.of(j as usize).contains(&(i as u32)));
            }
        }
    }

    #[test]
    fn cell_list_matches_brute_force() {
        check::<1>();
        check::<2>();
        check::<3>();
    }

    #[test]
    fn boundary_of_the_support() {
        // Pairs at 0.9999, 1 and 1.0001 of the support radius.
        let h = vec![0.5; 2];
        for (f, expect) in [(0.9999, true), (1.0, false), (1.0001, false)] {
            let x = vec![[0.0, 0.0], [f * SUPPORT * 0.5, 0.0]];
            let nl = NeighborList::build(&x, &h, 2);
            assert_eq!(
                !nl.of(0).is_empty(),
                expect,
                "separation {f} of the support"
            );
            assert_eq!(nl, NeighborList::brute_force(&x, &h, 2));
        }
    }
}
