//! Neighbour search: a cell list over cells of edge 2 h_max, and the per-particle
//! neighbour lists (compressed rows) that both SPH passes read.
//!
//! j is a neighbour of i when |x_i - x_j| < 2 h_ij with h_ij = (h_i + h_j)/2, j != i. The
//! criterion is symmetric, so the lists are too. Lists are built in parallel, one
//! particle at a time, in a fixed order (by cell, then index): any thread count gives
//! the same lists.

use crate::kernel::SUPPORT;
// The mask of a row runs over whole vectors of this many candidates.
use crate::simd::isa::LANES;
use crate::simd::scratch::Pooled;
use rayon::prelude::*;

#[cfg(target_arch = "x86_64")]
use crate::simd::{pick_avx2, pick_avx512};
mod refresh;

/// Which packed pick the search and the skin's filter use, if any: `simd::pick_avx512` (AVX-512
/// compress) or `simd::pick_avx2` (a byte shuffle), by the instruction set the pair loops use
/// (`HUGONIOT_SIMD` narrows it for both), where the CPU counts bits. Otherwise the portable
/// path: a byte mask, then a branch-free pick.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Pick {
    Portable,
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    Avx2,
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    Avx512,
}

#[inline]
fn packed_pick() -> Pick {
    #[cfg(target_arch = "x86_64")]
    {
        use crate::simd::isa::{isa, Isa};
        if !std::arch::is_x86_feature_detected!("popcnt") {
            return Pick::Portable;
        }
        match isa() {
            Isa::Avx512 => Pick::Avx512,
            Isa::Avx2 => Pick::Avx2,
            Isa::Baseline => Pick::Portable,
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    Pick::Portable
}

/// Particles sorted into cells of edge `cell` (sorted keys; a cell's members are found
/// by binary search, so far-flung particles cost nothing).
pub struct CellGrid<const D: usize> {
    origin: [f64; D],
    cell: f64,
    dims: [u64; D],
    /// A query covers the cells within `reach` of its own along each axis.
    reach: i64,
    /// The particle indices in cell order (by cell key, then index).
    members: Vec<u32>,
    /// Dense table, when the box has few enough cells: the particles of cell k are
    /// `members[start[k]..start[k + 1]]`.
    start: Vec<u32>,
    /// Otherwise (a sparse box), the cell key of each entry of `members` (sorted): the
    /// members of a row of cells are found by binary search,
    keys: Vec<u64>,
    /// among the entries of the row's column (the cells that differ only along the first
    /// axis), which are `keys[column[c]..column[c + 1]]` for column c = key / dims[0] (empty
    /// when even the columns are too many: then among all the keys).
    column: Vec<u32>,
    /// Buffers of `rebuild` kept for the next: each particle's cell key, the fill counters
    /// of the dense table, the (key, index) entries of the sparse one.
    scratch_keys: Vec<u64>,
    scratch_fill: Vec<u32>,
    scratch_entries: Vec<(u64, u32)>,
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
        let mut grid = Self::empty();
        grid.rebuild(x, cell, reach);
        grid
    }

    /// `with_reach` in this thread's grid of the last search or ghosts (`Pooled`), binned
    /// again: the grids of a step allocate nothing once their buffers are large enough.
    fn pooled(x: &[[f64; D]], cell: f64, reach: usize) -> Pooled<Self> {
        let mut grid = Pooled::take(|| Box::new(Self::empty()));
        grid.rebuild(x, cell, reach);
        grid
    }

    /// A grid of no particles, whose buffers `rebuild` fills.
    pub fn empty() -> Self {
        CellGrid {
            origin: [0.0; D],
            cell: 1.0,
            dims: [1; D],
            reach: 1,
            members: Vec::new(),
            start: Vec::new(),
            keys: Vec::new(),
            column: Vec::new(),
            scratch_keys: Vec::new(),
            scratch_fill: Vec::new(),
            scratch_entries: Vec::new(),
        }
    }

    /// `with_reach` in this grid's buffers: a grid kept between steps (`Pooled`) bins the
    /// particles again without allocating once its buffers are large enough.
    pub fn rebuild(&mut self, x: &[[f64; D]], cell: f64, reach: usize) {
        let (mut lo, mut hi) =
            crate::math::bounds(x.par_iter().with_min_len(crate::parallel::LIGHT).copied());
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
        self.origin = lo;
        self.cell = cell;
        self.dims = dims;
        self.reach = reach.max(1) as i64;
        self.members.clear();
        self.start.clear();
        self.keys.clear();
        self.column.clear();
        let mut keys = std::mem::take(&mut self.scratch_keys);
        keys.clear();
        {
            let grid = &*self;
            keys.par_extend(
                x.par_iter()
                    .with_min_len(crate::parallel::LIGHT)
                    .map(|p| grid.key(&grid.coords(p))),
            );
        }
        let cells = dims
            .iter()
            .try_fold(1u64, |a, &d| a.checked_mul(d))
            .unwrap_or(u64::MAX);
        // The dense table costs 8 B a cell (the starts and the fill counters) and passes over
        // them: it is kept to DENSE_CELLS_PER_PARTICLE cells a particle. A splashing bird's
        // box outgrows that (V5: 70-80 cells a particle by 0.7 ms, the splash a thin sheet
        // along the wall); sorted keys with a table of columns then serve.
        let dense_limit = DENSE_CELLS_PER_PARTICLE * x.len() as u64 + 65536;
        if cells <= dense_limit {
            // A counting sort: O(N), and a cell's members come out in index order, which
            // is the order the sorted entries give.
            let start = &mut self.start;
            start.resize(cells as usize + 1, 0);
            for &k in &keys {
                start[k as usize + 1] += 1;
            }
            for k in 1..start.len() {
                start[k] += start[k - 1];
            }
            let fill = &mut self.scratch_fill;
            fill.clear();
            fill.extend_from_slice(start);
            let members = &mut self.members;
            members.resize(x.len(), 0);
            for (i, &k) in keys.iter().enumerate() {
                let slot = &mut fill[k as usize];
                members[*slot as usize] = i as u32;
                *slot += 1;
            }
        } else {
            // A sparse box (say, debris spread far): sorted keys, found by binary search.
            let entries = &mut self.scratch_entries;
            entries.clear();
            entries.extend(keys.iter().enumerate().map(|(i, &k)| (k, i as u32)));
            entries.par_sort_unstable();
            self.keys.extend(entries.iter().map(|e| e.0));
            self.members.extend(entries.iter().map(|e| e.1));
            // A splash along a wall fills a thin sheet of a wide box: its columns are few
            // even where its cells are not.
            let columns = cells / dims[0];
            if columns <= dense_limit {
                let column = &mut self.column;
                column.resize(columns as usize + 1, 0);
                for &k in &self.keys {
                    column[(k / dims[0]) as usize + 1] += 1;
                }
                for c in 1..column.len() {
                    column[c] += column[c - 1];
                }
            }
        }
        self.scratch_keys = keys;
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

    /// Call `f(key_lo, key_hi)` for every row of cells within `reach` of `p`'s cell along
    /// the first axis that lies in the box: the row's cells have the consecutive keys
    /// key_lo..=key_hi. Rows come in increasing key order.
    #[inline]
    fn for_each_row(&self, p: &[f64; D], mut f: impl FnMut(u64, u64)) {
        let c = self.coords(p);
        let r = self.reach;
        let x_lo = (c[0] - r).max(0);
        let x_hi = (c[0] + r).min(self.dims[0] as i64 - 1);
        // The rows' cells across the first axis, within the box; counted off like the
        // digits of a number, the second axis the fastest (no division per row).
        let mut lo = [0i64; D];
        let mut hi = [0i64; D];
        for k in 1..D {
            lo[k] = (c[k] - r).max(0);
            hi[k] = (c[k] + r).min(self.dims[k] as i64 - 1);
            if lo[k] > hi[k] {
                return;
            }
        }
        let mut cc = lo;
        cc[0] = x_lo;
        loop {
            let key_lo = self.key(&cc);
            f(key_lo, key_lo + (x_hi - x_lo) as u64);
            let mut k = 1;
            loop {
                if k >= D {
                    return;
                }
                if cc[k] < hi[k] {
                    cc[k] += 1;
                    break;
                }
                cc[k] = lo[k];
                k += 1;
            }
        }
    }

    /// Call `f(j)` for every particle in the cells within `reach` of `p`'s cell (candidates;
    /// the caller checks the distance). Order: by cell key, then particle index. The cells
    /// of one row along the first axis have consecutive keys, so a row is one range.
    #[inline]
    pub fn for_each_candidate(&self, p: &[f64; D], mut f: impl FnMut(usize)) {
        self.for_each_row(p, |key_lo, key_hi| {
            let (a, b) = self.row_range(key_lo, key_hi);
            for &j in &self.members[a..b] {
                f(j as usize);
            }
        });
    }

    /// The range of `members` that holds the cells key_lo..=key_hi.
    #[inline]
    fn row_range(&self, key_lo: u64, key_hi: u64) -> (usize, usize) {
        if !self.start.is_empty() {
            (
                self.start[key_lo as usize] as usize,
                self.start[key_hi as usize + 1] as usize,
            )
        } else {
            let (first, last) = if self.column.is_empty() {
                (0, self.keys.len())
            } else {
                // A row lies in one column.
                let c = (key_lo / self.dims[0]) as usize;
                (self.column[c] as usize, self.column[c + 1] as usize)
            };
            let keys = &self.keys[first..last];
            let lo = keys.partition_point(|&k| k < key_lo);
            let hi = lo + keys[lo..].partition_point(|&k| k <= key_hi);
            (first + lo, first + hi)
        }
    }

    /// The particle indices in cell order (by cell key, then index).
    pub fn members(&self) -> &[u32] {
        &self.members
    }

    /// The key of the cell `p` is binned in.
    #[inline]
    pub fn cell_key(&self, p: &[f64; D]) -> u64 {
        self.key(&self.coords(p))
    }

    /// The candidates of `p` as ranges of `members()`, one per non-empty row of cells (the
    /// same for every point of one cell), into `out`.
    pub fn candidate_ranges(&self, p: &[f64; D], out: &mut Vec<(usize, usize)>) {
        out.clear();
        self.for_each_row(p, |key_lo, key_hi| {
            let (lo, hi) = self.row_range(key_lo, key_hi);
            if hi > lo {
                out.push((lo, hi));
            }
        });
    }
}

/// Up to this many cells a particle (plus 65 536), a grid is a dense table of cells;
/// beyond it, sorted keys.
const DENSE_CELLS_PER_PARTICLE: u64 = 32;

/// log2 of the particles per block of the neighbour lists for n particles: blocks are the
/// unit of parallel work of a search, so a case of a thousand particles gets blocks of 32
/// (both threads busy), and a large one blocks of 512 (few, large buffers).
fn block_shift(n: usize) -> u32 {
    (n / 64).max(1).ilog2().clamp(5, 9)
}

/// Neighbour lists, block by block: with B = 2^shift particles a block, the lists of
/// particles `b B .. (b + 1) B` lie back to back in `blocks[b]`, and particle i's list
/// starts at `starts[i + i / B]` of its block and ends where the next entry says (each
/// block has one closing entry). A rebuild reuses every buffer, so the step loop does not
/// allocate here once the lists have grown to their size.
#[derive(Debug, Clone, Default)]
pub struct NeighborList {
    /// Scratch: positions and h in cell order (see `rebuild_rows`).
    sorted: Vec<f64>,
    blocks: Vec<Vec<u32>>,
    starts: Vec<u32>,
    shift: u32,
    n: usize,
    /// The candidate lists `update` filters, when it keeps a skin.
    skin: Option<Box<Skin>>,
    /// The lists' state between `refresh` calls, when they serve particle by particle.
    local: Option<Box<refresh::Local>>,
    /// Updates, those that searched the cells, and those that filtered a skin's
    /// candidates (statistics; an update with a skin that did neither kept its lists).
    updates: u64,
    searches: u64,
    filters: u64,
    /// The lists that `refresh` searched again one by one (statistics).
    refreshed: u64,
}

/// A Verlet skin, in two layers. The candidates: the pairs within the support plus
/// `delta`, at the positions and h of their search (`x_ref`, `h_ref`). The lists: the
/// candidates within the support plus `inner` (a quarter of the skin), at the positions
/// and h of their filter (`x_in`, `h_in`). While every particle has moved, relative to
/// every other, by less than what `inner` leaves after the growth of h, the lists still
/// hold every pair within the support and serve as they are; when they do not, and the
/// candidates still hold every pair within the support plus `inner`, the lists are
/// filtered from them again; else the candidates are searched again.
///
/// A pair of the lists beyond the support adds exactly nothing to any sum of the passes
/// (every kernel and its gradient are 0 there, and the viscosity's largest mu leaves it
/// out), so the lists' extra pairs do not change the physics; they do change where each
/// pair falls among the lanes of the fixed-order sums, so the bits depend on the
/// reference: a checkpoint keeps it (`transfer`).
#[derive(Debug, Clone, Default)]
struct Skin {
    /// The candidates, each particle's sorted by index.
    lists: NeighborList,
    /// Positions (D per particle) and h at the search.
    x_ref: Vec<f64>,
    h_ref: Vec<f64>,
    delta: f64,
    /// Positions and h at the lists' filter, and the lists' margin beyond the support
    /// (0: the lists are exact, and are filtered at every update).
    x_in: Vec<f64>,
    h_in: Vec<f64>,
    inner: f64,
}

/// The share of the skin that the lists keep beyond the support (see `Skin`). The lists
/// hold about (1 + skin / 4)^D times the pairs of the exact ones: with the default skin of
/// 0.1, 5% more in 2D and 8% in 3D.
const INNER: f64 = 0.25;

/// Whether pairs within the support at (x, h) were all within the support plus `room` at
/// (x_ref, h_ref): a pair now within SUPPORT h_ij was there within
/// SUPPORT h_ij_ref + SUPPORT dh + |dx_i - dx_j|, with dh the largest growth of an h and
/// |dx_i - dx_j| at most the diagonal of the box that bounds every displacement (a body
/// moving as a whole costs nothing).
fn covered<const D: usize>(
    x: &[[f64; D]],
    h: &[f64],
    x_ref: &[f64],
    h_ref: &[f64],
    room: f64,
) -> bool {
    if h_ref.len() != h.len() || x_ref.len() != D * x.len() {
        return false;
    }
    let moved = crate::math::spread(
        x.par_iter()
            .zip(x_ref.par_chunks(D))
            .with_min_len(crate::parallel::LIGHT)
            .map(|(p, r)| -> [f64; D] { std::array::from_fn(|k| p[k] - r[k]) }),
    );
    let grow = h
        .par_iter()
        .zip(h_ref.par_iter())
        .with_min_len(crate::parallel::LIGHT)
        .map(|(&h, &r)| h - r)
        .reduce(|| 0.0, f64::max);
    // (A NaN position is skipped here; `check_state` stops the run after the step.)
    moved + SUPPORT * grow <= room
}

/// Two lists are equal when every particle has the same neighbours in the same order (the
/// scratch does not count).
impl PartialEq for NeighborList {
    fn eq(&self, other: &Self) -> bool {
        self.n == other.n && (0..self.n).all(|i| self.of(i) == other.of(i))
    }
}

impl NeighborList {
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        let b = i >> self.shift;
        let k = i + b;
        &self.blocks[b][self.starts[k] as usize..self.starts[k + 1] as usize]
    }

    /// The search's scratch buffer (positions and h in cell order, read only inside
    /// `update`), lent to other work between updates: the passes' neighbour records
    /// (`Rates::neighbour_scalars`) use the same memory (32 B a particle in 3D).
    pub fn lend_scratch(&mut self) -> Vec<f64> {
        std::mem::take(&mut self.sorted)
    }

    /// Take a buffer back for the scratch (the one `lend_scratch` gave, say), keeping the
    /// larger of it and the one held.
    pub fn return_scratch(&mut self, buffer: Vec<f64>) {
        if buffer.capacity() > self.sorted.capacity() {
            self.sorted = buffer;
        }
    }

    /// (updates, searches): how many `update` calls there were, and how many of them
    /// searched the cells (the others filtered the candidates of the skin).
    pub fn update_counts(&self) -> (u64, u64) {
        (self.updates, self.searches)
    }

    /// How many updates filtered a skin's candidates into new lists (the others with a
    /// skin kept the lists they had, or searched them anew after a resume).
    pub fn filter_count(&self) -> u64 {
        self.filters
    }

    /// How many lists `refresh` searched again one by one (not counting its searches of
    /// every list, which `update_counts` has).
    pub fn refreshed_count(&self) -> u64 {
        self.refreshed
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

    /// The entries of the lists within the support at (x, h): the neighbour pairs, where
    /// `total_pairs` also counts the pairs a skin's lists keep beyond it (see `update`).
    /// An entry past `x` (a ghost of the last evaluation, since removed) counts: with
    /// ghosts the lists are exact.
    pub fn pairs_within<const D: usize>(&self, x: &[[f64; D]], h: &[f64]) -> usize {
        (0..self.n.min(x.len()).min(h.len()))
            .into_par_iter()
            .map(|i| {
                self.of(i)
                    .iter()
                    .filter(|&&j| {
                        let j = j as usize;
                        j >= x.len().min(h.len()) || within_support(x, h, i, j)
                    })
                    .count()
            })
            .sum()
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
        self.skin = None;
        self.rebuild_with(x, h, n_query, 0.0);
    }

    /// The lists of the pairs within the support plus `delta` (>= 0).
    fn rebuild_with<const D: usize>(
        &mut self,
        x: &[[f64; D]],
        h: &[f64],
        n_query: usize,
        delta: f64,
    ) {
        let grid = search_grid(x, h, delta);
        self.n = n_query;
        self.rebuild_rows(&grid, x, h, delta);
    }

    /// The lists of the n particles of `x` (no ghosts), each searched again only where
    /// its particle's surroundings deformed since its last search (see `refresh.rs`). A
    /// list holds the pairs within the support plus `margin` at its search, and serves
    /// while no particle can have come closer to it than that margin allows; the others
    /// are searched again at these positions. A pair beyond the support adds exactly
    /// nothing to any sum (see `Skin`), so the physics is that of exact lists.
    ///
    /// All lists are searched, with `margin`, on the first call, after any other update,
    /// where the coarse grid of the bound would be too large, and where more than half of
    /// them would be searched anyway; until then the margin of that search stays. Each
    /// list depends on the positions at its own search: a checkpoint keeps the lists
    /// themselves (`transfer`). Returns how many lists were searched.
    pub fn refresh<const D: usize>(&mut self, x: &[[f64; D]], h: &[f64], margin: f64) -> usize {
        let n = x.len().min(h.len());
        let (x, h) = (&x[..n], &h[..n]);
        self.updates += 1;
        if let Some(sk) = self.skin.as_mut() {
            // The lists are no longer those of the skin's reference.
            sk.inner = 0.0;
        }
        let mut local = self.local.take().unwrap_or_default();
        let stale = if self.n == n && local.fits::<D>(n) {
            local.advance(x, h)
        } else {
            None
        };
        let searched = match stale {
            Some(0) => 0,
            Some(k) if 2 * k <= n => {
                self.search_stale(x, h, &mut local);
                self.refreshed += k as u64;
                k
            }
            _ => {
                self.rebuild_with(x, h, n, margin.max(0.0));
                local.restart(x, h, margin.max(0.0));
                let largest = self.blocks.iter().map(Vec::len).max().unwrap_or(0);
                local.size_spares(largest + largest / 8 + 64);
                self.searches += 1;
                n
            }
        };
        self.local = Some(local);
        searched
    }

    /// Search again, at (x, h) and with the margin of `local`, the lists that `local` has
    /// stale, and clear their sums; a block of lists without one stays as it is.
    fn search_stale<const D: usize>(
        &mut self,
        x: &[[f64; D]],
        h: &[f64],
        local: &mut refresh::Local,
    ) {
        let n = self.n;
        let delta = local.margin;
        let grid = search_grid(x, h, delta);
        let col = self.sort_columns(&grid, x, h);
        let rows = Rows::new(&grid, &self.sorted, col);
        let block = 1usize << self.shift;
        let loc = &*local;
        let spares = &local.spares;
        self.blocks
            .par_iter_mut()
            .zip(self.starts.par_chunks_mut(block + 1))
            .enumerate()
            .for_each(|(b, (idx, starts))| {
                let first = b * block;
                let last = ((b + 1) * block).min(n);
                if !(first..last).any(|i| loc.stale(i)) {
                    return;
                }
                let mut rc = Pooled::take(|| Box::new(RowCache::default()));
                rc.reset();
                // This thread's spare buffer (sized at the last search of every list).
                let slot = rayon::current_thread_index().unwrap_or(0) % spares.len().max(1);
                let mut guard = spares
                    .get(slot)
                    .map(|m| m.lock().unwrap_or_else(|e| e.into_inner()));
                let mut own = Vec::new();
                let out: &mut Vec<u32> = match guard.as_mut() {
                    Some(g) => g,
                    None => &mut own,
                };
                out.clear();
                for i in first..last {
                    let (a, e) = (starts[i - first] as usize, starts[i - first + 1] as usize);
                    starts[i - first] = out.len() as u32;
                    if loc.stale(i) {
                        rows.pick(&mut rc, x, h, i, delta, out);
                    } else {
                        out.extend_from_slice(&idx[a..e]);
                    }
                }
                starts[last - first] = out.len() as u32;
                // Copied back, so that each block keeps its own buffer (and its room).
                idx.clear();
                idx.extend_from_slice(out);
            });
        local.clear_stale();
    }

    /// `rebuild` over a cell grid. Positions and h are first copied in the grid's cell
    /// order (structure of arrays), so each row of candidate cells is a contiguous range:
    /// the distance test of a whole row runs as one vectorised loop into a mask, and the
    /// neighbours are then picked out without a branch. Same lists, same order.
    fn rebuild_rows<const D: usize>(
        &mut self,
        grid: &CellGrid<D>,
        x: &[[f64; D]],
        h: &[f64],
        delta: f64,
    ) {
        let col = self.sort_columns(grid, x, h);
        let rows = Rows::new(grid, &self.sorted, col);
        let (blocks, starts, shift) = (&mut self.blocks, &mut self.starts, &mut self.shift);
        fill(
            blocks,
            starts,
            shift,
            self.n,
            |rc: &mut RowCache, i, idx| rows.pick(rc, x, h, i, delta, idx),
        );
    }

    /// Copy the positions and h into `sorted` in the grid's cell order, one column each
    /// (structure of arrays), each padded with LANES entries far away so that the mask of
    /// a row can always run over whole vectors. Returns the columns' length.
    fn sort_columns<const D: usize>(
        &mut self,
        grid: &CellGrid<D>,
        x: &[[f64; D]],
        h: &[f64],
    ) -> usize {
        let members = grid.members();
        let n = members.len();
        let col = n + LANES;
        self.sorted.resize((D + 1) * col, 0.0);
        let (pos, hs) = self.sorted.split_at_mut(D * col);
        for (c, column) in pos.chunks_mut(col).enumerate() {
            column[..n]
                .par_iter_mut()
                .zip(members.par_iter())
                .with_min_len(crate::parallel::LIGHT)
                .for_each(|(v, &j)| *v = x[j as usize][c]);
            column[n..].fill(f64::INFINITY);
        }
        hs[..n]
            .par_iter_mut()
            .zip(members.par_iter())
            .with_min_len(crate::parallel::LIGHT)
            .for_each(|(v, &j)| *v = h[j as usize]);
        hs[n..].fill(0.0);
        col
    }

    /// The lists of `rebuild`, or more, through a Verlet skin of `skin` times the largest
    /// support (see `Skin`): the pairs of the first `n_query` particles within the support
    /// plus that skin (candidates) are searched again only when those particles have moved
    /// (or their h grown) by more than the skin allows since the last search; the lists are
    /// filtered from the candidates, and without ghosts they keep the pairs within a
    /// quarter of the skin beyond the support, and serve until the particles have moved by
    /// that much. The ghosts (the positions after `n_query`) are new at every evaluation:
    /// with ghosts the lists are exact, filtered each time, and the ghosts follow the
    /// particles in each list. With `skin` = 0, exactly `rebuild`. Returns whether the
    /// candidates were searched.
    ///
    /// The lists do not depend on when the candidates were found (the particles in index
    /// order, then the ghosts in the order of their own cell list; without ghosts, those
    /// within the support plus the margin at the lists' reference), so a run resumed from a
    /// checkpoint, which keeps the reference but no candidates, gets the same lists.
    pub fn update<const D: usize>(
        &mut self,
        x: &[[f64; D]],
        h: &[f64],
        n_query: usize,
        skin: f64,
    ) -> bool {
        self.updates += 1;
        // The lists found here do not follow `refresh`'s sums (their buffers stay).
        if let Some(l) = self.local.as_mut() {
            l.forget();
        }
        if skin.is_nan() || skin <= 0.0 {
            // Candidates found earlier stay: they may serve again when the skin does; the
            // lists are new (exact).
            let mut kept = self.skin.take();
            if let Some(k) = kept.as_mut() {
                k.inner = 0.0;
            }
            self.rebuild(x, h, n_query);
            self.skin = kept;
            self.searches += 1;
            return true;
        }
        let (xr, hr) = (&x[..n_query], &h[..n_query]);
        let mut sk = self.skin.take().unwrap_or_default();
        let no_ghosts = x.len() == n_query;
        if no_ghosts && sk.inner > 0.0 && covered(xr, hr, &sk.x_in, &sk.h_in, sk.inner) {
            if self.n != n_query {
                // Resumed from a checkpoint: the lists of the reference, found again (every
                // pair within the support plus the margin there, in index order: the lists
                // the filter gave).
                let at: Vec<[f64; D]> = sk
                    .x_in
                    .chunks_exact(D)
                    .map(|c| std::array::from_fn(|k| c[k]))
                    .collect();
                self.rebuild_with(&at, &sk.h_in, n_query, sk.inner);
                self.sort_each();
                self.searches += 1;
            }
            self.skin = Some(sk);
            return false;
        }
        let h_max = crate::math::largest(hr);
        let inner = if no_ghosts {
            INNER * skin * SUPPORT * h_max
        } else {
            0.0
        };
        // The candidates must hold every pair within the support plus the lists' margin.
        let searched =
            !(sk.lists.n == n_query && covered(xr, hr, &sk.x_ref, &sk.h_ref, sk.delta - inner));
        if searched {
            self.searches += 1;
            sk.delta = skin * SUPPORT * h_max;
            sk.lists.rebuild_with(xr, hr, n_query, sk.delta);
            sk.lists.sort_each();
            sk.x_ref.clear();
            sk.x_ref.extend(xr.iter().flatten());
            sk.h_ref.clear();
            sk.h_ref.extend_from_slice(hr);
        }
        let ghosts = Ghosts::new(x, h, n_query);
        self.filter(&sk.lists, x, h, ghosts.as_ref(), inner);
        self.filters += 1;
        sk.inner = inner;
        sk.x_in.clear();
        sk.h_in.clear();
        if inner > 0.0 {
            sk.x_in.extend(xr.iter().flatten());
            sk.h_in.extend_from_slice(hr);
        }
        self.skin = Some(sk);
        searched
    }

    /// Write or read the lists' reference (checkpoints; see `Skin`): the positions and h
    /// at the lists' filter and their margin, or nothing (a margin of 0) when the lists
    /// are exact. Read, the next `update` finds the same lists again from it. Where the
    /// lists serve particle by particle (`refresh`), each depends on the positions at its
    /// own search: then the lists themselves, with `refresh`'s sums, margin and last
    /// positions, so that the next `refresh` goes on as the run would have.
    pub fn transfer(&mut self, c: &mut impl crate::checkpoint::Codec) {
        let sk = self.skin.get_or_insert_with(Default::default);
        c.val(&mut sk.inner);
        c.vec(&mut sk.x_in);
        c.vec(&mut sk.h_in);
        if c.reading() {
            // The lists held are not those of the reference (they are the initial state's,
            // say); the candidates neither.
            self.n = 0;
            sk.lists = NeighborList::default();
        }
        let mut kept = usize::from(
            self.local
                .as_ref()
                .is_some_and(|l| self.n > 0 && l.moved.len() == self.n),
        );
        c.usize(&mut kept);
        if kept == 1 {
            let local = self.local.get_or_insert_with(Default::default);
            c.val(&mut local.margin);
            c.vec(&mut local.moved);
            c.vec(&mut local.x_prev);
            c.vec(&mut local.h_prev);
            c.usize(&mut self.n);
            let mut shift = self.shift as usize;
            c.usize(&mut shift);
            self.shift = shift as u32;
            c.vec(&mut self.starts);
            c.nested(&mut self.blocks);
            if c.reading() && !self.well_formed() {
                // A damaged checkpoint (its checksum is tested first): search again.
                self.local = None;
                self.n = 0;
            }
        } else if c.reading() {
            self.local = None;
        }
    }

    /// Whether the blocks and starts hold n lists of indices below n, the layout `of`
    /// reads, with `refresh`'s state of as many particles.
    fn well_formed(&self) -> bool {
        let n = self.n;
        if self.shift > 31 || self.local.as_ref().is_none_or(|l| l.moved.len() != n) {
            return false;
        }
        let block = 1usize << self.shift;
        let nblocks = n.div_ceil(block);
        if self.blocks.len() != nblocks || self.starts.len() != n + nblocks {
            return false;
        }
        (0..nblocks).all(|b| {
            let last = ((b + 1) * block).min(n);
            let st = &self.starts[b * (block + 1)..last + b + 1];
            let buf = &self.blocks[b];
            st.windows(2).all(|w| w[0] <= w[1])
                && st.last().is_some_and(|&e| e as usize <= buf.len())
                && buf.iter().all(|&j| (j as usize) < n)
        })
    }

    /// Sort every particle's list by index.
    fn sort_each(&mut self) {
        self.blocks
            .par_iter_mut()
            .zip(self.starts.par_chunks((1 << self.shift) + 1))
            .for_each(|(idx, starts)| {
                for w in starts.windows(2) {
                    idx[w[0] as usize..w[1] as usize].sort_unstable();
                }
            });
    }

    /// These lists: the pairs of `candidates` within the support plus `delta`, in the
    /// candidates' order, then those with the ghosts (within the support). `candidates` are
    /// a search over the first `candidates.n` particles of x (`rebuild_with`), so they
    /// index only those.
    fn filter<const D: usize>(
        &mut self,
        candidates: &NeighborList,
        x: &[[f64; D]],
        h: &[f64],
        ghosts: Option<&Ghosts<D>>,
        delta: f64,
    ) {
        self.n = candidates.n;
        // The packed picks gather with i32 offsets (D per particle) and read unchecked:
        // the candidates are a search over the first `candidates.n` particles, so every
        // index is below that.
        let packed = if D * x.len() < i32::MAX as usize && candidates.n <= x.len().min(h.len()) {
            packed_pick()
        } else {
            Pick::Portable
        };
        fill(
            &mut self.blocks,
            &mut self.starts,
            &mut self.shift,
            self.n,
            |keep: &mut Vec<u8>, i, idx| {
                let cand = candidates.of(i);
                #[cfg(target_arch = "x86_64")]
                if packed != Pick::Portable {
                    // SAFETY: the instruction set and POPCNT (above), every candidate below
                    // candidates.n <= x.len(), h.len(), and D x.len() < 2^31.
                    unsafe {
                        match packed {
                            Pick::Avx512 => {
                                pick_avx512::near::<D>(&x[i], h[i], delta, x, h, cand, idx)
                            }
                            _ => pick_avx2::near::<D>(&x[i], h[i], delta, x, h, cand, idx),
                        }
                    };
                    if let Some(g) = ghosts {
                        g.search(&x[i], h[i], x, h, idx);
                    }
                    return;
                }
                keep.resize(cand.len(), 0);
                near_isa::<D>(&x[i], h[i], delta, x, h, cand, keep);
                let mut end = idx.len();
                idx.resize(end + cand.len(), 0);
                for (&j, &k) in cand.iter().zip(keep.iter()) {
                    idx[end] = j;
                    end += k as usize;
                }
                idx.truncate(end);
                if let Some(g) = ghosts {
                    g.search(&x[i], h[i], x, h, idx);
                }
            },
        );
    }

    /// Lists given whole (sorted or not), in the same layout.
    pub fn from_lists(lists: &[Vec<u32>]) -> Self {
        let n = lists.len();
        let shift = block_shift(n);
        let block = 1 << shift;
        let nblocks = n.div_ceil(block);
        let mut nl = NeighborList {
            sorted: Vec::new(),
            blocks: vec![Vec::new(); nblocks],
            starts: Vec::with_capacity(n + nblocks),
            shift,
            n,
            skin: None,
            local: None,
            updates: 0,
            searches: 0,
            filters: 0,
            refreshed: 0,
        };
        for (b, chunk) in lists.chunks(block).enumerate() {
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
                    .filter(|&j| j != i && within_support(x, h, i, j))
                    .map(|j| j as u32)
                    .collect()
            })
            .collect();
        Self::from_lists(&lists)
    }
}

/// The cell grid of a search for the pairs within the support plus `delta`: cells of half
/// the largest reach, a query covering two cells each way.
fn search_grid<const D: usize>(x: &[[f64; D]], h: &[f64], delta: f64) -> Pooled<CellGrid<D>> {
    let h_max = crate::math::largest(h);
    let cell = (0.5 * (SUPPORT * h_max + delta)).max(f64::MIN_POSITIVE);
    CellGrid::pooled(x, cell, 2)
}

/// A search's grid with the positions and h in its cell order (`sort_columns`): the
/// candidates of each row of cells are a contiguous range, so the distance test of a whole
/// row runs as one vectorised loop, and the neighbours are then picked out without a
/// branch.
struct Rows<'a, const D: usize> {
    grid: &'a CellGrid<D>,
    pos: [&'a [f64]; D],
    hs: &'a [f64],
    packed: Pick,
}

impl<'a, const D: usize> Rows<'a, D> {
    fn new(grid: &'a CellGrid<D>, sorted: &'a [f64], col: usize) -> Self {
        Rows {
            grid,
            pos: std::array::from_fn(|c| &sorted[c * col..(c + 1) * col]),
            hs: &sorted[D * col..(D + 1) * col],
            packed: packed_pick(),
        }
    }

    /// Append to `idx` the particles within the support plus `delta` of particle i, in
    /// cell order (then index order in a cell).
    #[inline]
    fn pick(
        &self,
        rc: &mut RowCache,
        x: &[[f64; D]],
        h: &[f64],
        i: usize,
        delta: f64,
        idx: &mut Vec<u32>,
    ) {
        let (grid, pos, hs) = (self.grid, &self.pos, self.hs);
        let members = grid.members();
        let xi = x[i];
        let hi = h[i];
        // Particles in index order mostly follow each other through a cell, so the rows
        // of the last one are usually still right.
        let key = grid.cell_key(&xi);
        if key != rc.cell || rc.ranges.is_empty() {
            grid.candidate_ranges(&xi, &mut rc.ranges);
            rc.cell = key;
        }
        #[cfg(target_arch = "x86_64")]
        match self.packed {
            // SAFETY: `packed_pick` saw the instruction set and POPCNT; the ranges
            // index `members`, and the columns are longer still.
            Pick::Avx512 => {
                unsafe {
                    pick_avx512::rows::<D>(
                        &xi, hi, delta, pos, hs, members, &rc.ranges, i as u32, idx,
                    )
                };
                return;
            }
            Pick::Avx2 => {
                unsafe {
                    pick_avx2::rows::<D>(
                        &xi, hi, delta, pos, hs, members, &rc.ranges, i as u32, idx,
                    )
                };
                return;
            }
            Pick::Portable => {}
        }
        let total: usize = rc
            .ranges
            .iter()
            .map(|&(lo, hi)| (hi - lo).div_ceil(LANES) * LANES)
            .sum();
        rc.keep.resize(total, 0);
        mask_isa::<D>(&xi, hi, delta, pos, hs, &rc.ranges, &mut rc.keep);
        let mut end = idx.len();
        idx.resize(end + total, 0);
        let mut o = 0;
        for &(lo, hi_end) in &rc.ranges {
            for (&j, &k) in members[lo..hi_end].iter().zip(&rc.keep[o..]) {
                idx[end] = j;
                end += (k & (j != i as u32) as u8) as usize;
            }
            o += (hi_end - lo).div_ceil(LANES) * LANES;
        }
        idx.truncate(end);
    }
}

/// For each range (lo, hi) of the candidates in cell order, one after the other, each
/// padded to whole vectors of LANES: keep = 1 where the candidate (at pos[.][k], with h
/// hs[k]) is within the support, plus delta, of the particle at xi with h hi, else 0.
/// Branch-free and vectorised; `keep` holds the padded total.
#[inline(always)]
fn mask<const D: usize>(
    xi: &[f64; D],
    hi: f64,
    delta: f64,
    pos: &[&[f64]; D],
    hs: &[f64],
    ranges: &[(usize, usize)],
    keep: &mut [u8],
) {
    let mut o = 0;
    for &(lo, hi_end) in ranges {
        let blocks = (hi_end - lo).div_ceil(LANES);
        for b in 0..blocks {
            let s = lo + b * LANES;
            let p: [&[f64]; D] = std::array::from_fn(|c| &pos[c][s..s + LANES]);
            let h = &hs[s..s + LANES];
            let out = &mut keep[o..o + LANES];
            for k in 0..LANES {
                let mut r2 = 0.0;
                for c in 0..D {
                    let d = xi[c] - p[c][k];
                    r2 += d * d;
                }
                let support = SUPPORT * 0.5 * (hi + h[k]) + delta;
                out[k] = (r2 < support * support) as u8;
            }
            o += LANES;
        }
    }
}

crate::simd::isa::lane_dispatch! {
    fn mask_isa<const D: usize>(
        xi: &[f64; D],
        hi: f64,
        delta: f64,
        pos: &[&[f64]; D],
        hs: &[f64],
        ranges: &[(usize, usize)],
        keep: &mut [u8],
    ) => mask
}

/// Fill the lists of particles 0..n_query, block by block in parallel: `add(scratch, i, out)`
/// appends particle i's neighbours to `out` (its block's buffer); each block starts with a
/// fresh `S::default()` scratch. Any thread count gives the same lists.
fn fill<S: Scratch>(
    blocks: &mut Vec<Vec<u32>>,
    starts: &mut Vec<u32>,
    shift: &mut u32,
    n_query: usize,
    add: impl Fn(&mut S, usize, &mut Vec<u32>) + Sync,
) {
    *shift = block_shift(n_query);
    let block = 1 << *shift;
    let nblocks = n_query.div_ceil(block);
    blocks.resize_with(nblocks, Vec::new);
    starts.resize(n_query + nblocks, 0);
    blocks
        .par_iter_mut()
        .zip(starts.par_chunks_mut(block + 1))
        .enumerate()
        .for_each(|(b, (idx, starts))| {
            idx.clear();
            // This thread's scratch of the last block (no allocation per block and search).
            let mut scratch = Pooled::take(|| Box::new(S::default()));
            scratch.reset();
            let first = b * block;
            let last = ((b + 1) * block).min(n_query);
            for i in first..last {
                starts[i - first] = idx.len() as u32;
                add(&mut scratch, i, idx);
            }
            starts[last - first] = idx.len() as u32;
            // A buffer grows by doubling: keep it within a few per cent of its lists (the
            // lists are a fifth of the memory of a 3D run), and let the next search's lists
            // still fit without a new allocation as long as they grow by less than that.
            let len = idx.len();
            if idx.capacity() > len + len / 4 + 64 {
                idx.shrink_to(len + len / 16 + 64);
            }
        });
}

/// The scratch of a block of `fill`, kept between blocks on one thread (`Pooled`).
trait Scratch: Default + 'static {
    /// Forget what the last block left that could be taken for this one's (keeping the
    /// buffers' memory).
    fn reset(&mut self);
}

/// The filter's mask: sized and written before each use.
impl Scratch for Vec<u8> {
    fn reset(&mut self) {}
}

/// A block's scratch in `rebuild_rows`: the candidate rows of the last cell, and the mask.
#[derive(Default)]
struct RowCache {
    cell: u64,
    ranges: Vec<(usize, usize)>,
    keep: Vec<u8>,
}

impl Scratch for RowCache {
    /// The rows belong to another search's grid: empty ranges make the next particle find
    /// its own.
    fn reset(&mut self) {
        self.ranges.clear();
    }
}

/// The ghosts of one evaluation (positions `first..` of x) in a cell list of their own.
struct Ghosts<const D: usize> {
    first: usize,
    grid: Pooled<CellGrid<D>>,
    /// The box of the ghosts, widened by the largest support: no particle outside it has
    /// a ghost neighbour.
    lo: [f64; D],
    hi: [f64; D],
    h_max: f64,
}

impl<const D: usize> Ghosts<D> {
    /// None when x has no positions after `first`.
    fn new(x: &[[f64; D]], h: &[f64], first: usize) -> Option<Self> {
        let g = &x[first..];
        if g.is_empty() {
            return None;
        }
        let h_max = h.iter().cloned().fold(0.0f64, f64::max);
        let reach = SUPPORT * h_max;
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for p in g {
            for k in 0..D {
                lo[k] = lo[k].min(p[k] - reach);
                hi[k] = hi[k].max(p[k] + reach);
            }
        }
        let cell = (0.5 * reach).max(f64::MIN_POSITIVE);
        let grid = CellGrid::pooled(g, cell, 2);
        Some(Ghosts {
            first,
            grid,
            lo,
            hi,
            h_max,
        })
    }

    /// Append to `out` the ghosts within the support of the particle at xi with h hi, in
    /// the order of the ghosts' cell list.
    fn search(&self, xi: &[f64; D], hi: f64, x: &[[f64; D]], h: &[f64], out: &mut Vec<u32>) {
        if (0..D).any(|k| !(xi[k] >= self.lo[k] && xi[k] <= self.hi[k])) {
            return;
        }
        let reach = SUPPORT * 0.5 * (hi + self.h_max);
        let reach2 = reach * reach;
        self.grid.for_each_candidate(xi, |g| {
            let j = self.first + g;
            let r2 = dist2(xi, &x[j]);
            if r2 < reach2 {
                let support = SUPPORT * 0.5 * (hi + h[j]);
                if r2 < support * support {
                    out.push(j as u32);
                }
            }
        });
    }
}

/// keep[k] = 1 where candidate cand[k] (< x.len(), h.len()) is within the support, plus
/// delta, of the particle at xi with h hi, else 0: the test of `mask`, term by term, on
/// gathered positions.
#[inline(always)]
fn near<const D: usize>(
    xi: &[f64; D],
    hi: f64,
    delta: f64,
    x: &[[f64; D]],
    h: &[f64],
    cand: &[u32],
    keep: &mut [u8],
) {
    let largest = cand.iter().copied().max().unwrap_or(0) as usize;
    assert!(cand.is_empty() || largest < x.len().min(h.len()));
    for (&j, k) in cand.iter().zip(keep.iter_mut()) {
        let j = j as usize;
        // SAFETY: j <= largest < x.len(), h.len() (checked above).
        let (xj, hj) = unsafe { (x.get_unchecked(j), *h.get_unchecked(j)) };
        let r2 = dist2(xi, xj);
        let support = SUPPORT * 0.5 * (hi + hj) + delta;
        *k = (r2 < support * support) as u8;
    }
}

crate::simd::isa::lane_dispatch! {
    fn near_isa<const D: usize>(
        xi: &[f64; D],
        hi: f64,
        delta: f64,
        x: &[[f64; D]],
        h: &[f64],
        cand: &[u32],
        keep: &mut [u8],
    ) => near
}

/// Whether particles i and j are within the support of each other: the lists' test,
/// r^2 < (SUPPORT h_ij)^2.
#[inline]
fn within_support<const D: usize>(x: &[[f64; D]], h: &[f64], i: usize, j: usize) -> bool {
    let s = SUPPORT * 0.5 * (h[i] + h[j]);
    dist2(&x[i], &x[j]) < s * s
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

    /// `count` positions in the unit box and their h in [h0, h0 + dh), from the seed; and
    /// the generator, to draw on from there.
    fn cloud<const D: usize>(
        count: usize,
        seed: u64,
        h0: f64,
        dh: f64,
    ) -> (Vec<[f64; D]>, Vec<f64>, impl Iterator<Item = f64>) {
        let mut r = pseudo_random(usize::MAX, seed);
        let x: Vec<[f64; D]> = (0..count)
            .map(|_| std::array::from_fn(|_| r.next().unwrap()))
            .collect();
        let h: Vec<f64> = (0..count).map(|_| h0 + dh * r.next().unwrap()).collect();
        (x, h, r)
    }

    fn check<const D: usize>() {
        let n = 600;
        let (x, h, _) = cloud::<D>(n, 7 + D as u64, 0.03, 0.04);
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

    /// Lists refreshed particle by particle through a flow that moves one half of the
    /// cloud as a whole and shears, compresses and swells (h grows) the other: after every
    /// step each list holds every pair within the support, once, and not its particle;
    /// most lists serve many steps, and the steps that search some search not all.
    fn refresh_check<const D: usize>() {
        let n = 900;
        let (mut x, mut h, _) = cloud::<D>(n, 11 + D as u64, 0.03, 0.02);
        let support = SUPPORT * 0.05;
        let margin = 0.02 * support;
        let mut nl = NeighborList::default();
        let (mut searched, mut partial) = (0, 0);
        let steps = 60;
        for step in 0..steps {
            let searched_now = nl.refresh(&x, &h, margin);
            searched += searched_now;
            partial += usize::from(searched_now > 0 && searched_now < n);
            let exact = NeighborList::brute_force(&x, &h, n);
            for i in 0..n {
                let mut got = nl.of(i).to_vec();
                got.sort_unstable();
                let len = got.len();
                got.dedup();
                assert_eq!(
                    got.len(),
                    len,
                    "particle {i} in {D}D, step {step}: a pair twice"
                );
                assert!(!got.contains(&(i as u32)), "particle {i} lists itself");
                for &j in exact.of(i) {
                    assert!(
                        got.binary_search(&j).is_ok(),
                        "{D}D, step {step}: particle {i} lost neighbour {j}"
                    );
                }
            }
            // The flow: x_0 > 0.5 moves as a whole towards the rest; between 0.25 and 0.5
            // a shear along the last axis and a compression along the first; below 0.25
            // the particles stay where they are and their h grows.
            let t = step as f64;
            for (p, hp) in x.iter_mut().zip(h.iter_mut()) {
                if p[0] > 0.5 {
                    p[0] -= 1e-3;
                    p[D - 1] += 5e-4;
                } else if p[0] > 0.25 {
                    let s = (0.5 - p[0]) * (1.0 + (0.3 * t).sin());
                    p[D - 1] += 2e-3 * s;
                    p[0] -= 1e-3 * (p[0] - 0.25);
                } else {
                    *hp *= 1.0 + 2e-3 * (1.0 + (0.2 * t).cos());
                }
            }
        }
        assert!(partial > 0, "{D}D: no step searched only some lists");
        assert!(
            searched < n * steps / 3,
            "{D}D: {searched} lists searched in {steps} steps of {n}"
        );
    }

    #[test]
    fn refreshed_lists_hold_every_pair_within_the_support() {
        refresh_check::<1>();
        refresh_check::<2>();
        refresh_check::<3>();
    }

    #[test]
    fn a_lent_scratch_comes_back_and_the_lists_stay_the_same() {
        let n = 600;
        let (x, h, _) = cloud::<3>(n, 5, 0.03, 0.04);
        let mut nl = NeighborList::default();
        nl.update(&x, &h, n, 0.0);
        let first = nl.clone();
        // Lent, overwritten by other work, then given back: the next search refills it.
        let mut lent = nl.lend_scratch();
        assert!(
            lent.capacity() >= 4 * n,
            "the 3D scratch holds x, y, z and h"
        );
        lent.iter_mut().for_each(|v| *v = f64::NAN);
        nl.return_scratch(lent);
        nl.update(&x, &h, n, 0.0);
        assert!(nl == first, "the lists changed with a reused scratch");
        // A smaller buffer offered back is dropped; a larger one replaces the scratch.
        let held = nl.lend_scratch().capacity();
        nl.return_scratch(Vec::with_capacity(held + 64));
        nl.return_scratch(Vec::with_capacity(8));
        assert_eq!(nl.lend_scratch().capacity(), held + 64);
    }

    /// Sets equal to the brute-force lists, the particles first in index order.
    fn same_sets<const D: usize>(nl: &NeighborList, x: &[[f64; D]], h: &[f64], n: usize) {
        let slow = NeighborList::brute_force(x, h, n);
        for i in 0..n {
            let list = nl.of(i);
            let real = list.iter().take_while(|&&j| (j as usize) < n).count();
            assert!(list[..real].windows(2).all(|w| w[0] < w[1]), "particle {i}");
            assert!(
                list[real..].iter().all(|&j| j as usize >= n),
                "particle {i}"
            );
            let mut a = list.to_vec();
            a.sort_unstable();
            assert_eq!(a, slow.of(i), "particle {i} in {D}D");
        }
    }

    fn skin_check<const D: usize>() {
        let (n, ghosts) = (500, 100);
        let (mut x, h, mut r) = cloud::<D>(n + ghosts, 11 + D as u64, 0.03, 0.04);
        let mut nl = NeighborList::default();
        assert!(nl.update(&x, &h, n, 0.2), "the first update searches");
        same_sets(&nl, &x, &h, n);
        // Small random moves: the skin (0.2 of the largest support, 0.028) holds.
        let mut moved = 0;
        for _ in 0..4 {
            for p in x.iter_mut() {
                for c in p.iter_mut() {
                    *c += 0.002 * (r.next().unwrap() - 0.5);
                }
            }
            moved += 1;
            assert!(
                !nl.update(&x, &h, n, 0.2),
                "searched again after {moved} small moves"
            );
            same_sets(&nl, &x, &h, n);
            let mut fresh = NeighborList::default();
            fresh.update(&x, &h, n, 0.2);
            assert_eq!(
                nl, fresh,
                "the lists depend on when the candidates were found"
            );
        }
        // A large move of one particle: searched again.
        x[3][0] += 0.05;
        assert!(nl.update(&x, &h, n, 0.2));
        same_sets(&nl, &x, &h, n);
        // No skin: exactly `rebuild`.
        nl.update(&x, &h, n, 0.0);
        assert_eq!(nl, NeighborList::build(&x, &h, n));
    }

    /// Without ghosts the lists keep a margin of a quarter of the skin beyond the support
    /// and serve while the particles move by less: every pair within the support is in
    /// them, in index order, and none beyond the support plus the margin at their filter;
    /// a larger move filters them again.
    fn margin_check<const D: usize>() {
        let n = 500;
        let (mut x, h, mut r) = cloud::<D>(n, 3 + D as u64, 0.03, 0.04);
        let h_max = h.iter().cloned().fold(0.0, f64::max);
        let margin = INNER * 0.2 * SUPPORT * h_max;
        let mut nl = NeighborList::default();
        nl.update(&x, &h, n, 0.2);
        assert_eq!(nl.filter_count(), 1);
        let at_filter = x.clone();
        let wide = |i: usize, j: usize, at: &[[f64; D]]| {
            let s = SUPPORT * 0.5 * (h[i] + h[j]) + margin;
            dist2(&at[i], &at[j]) < s * s
        };
        let check = |nl: &NeighborList, x: &[[f64; D]], at: &[[f64; D]]| {
            let exact = NeighborList::brute_force(x, &h, n);
            for i in 0..n {
                let list = nl.of(i);
                assert!(list.windows(2).all(|w| w[0] < w[1]), "particle {i}");
                for &j in exact.of(i) {
                    assert!(list.contains(&j), "{D}D: pair {i} {j} missing");
                }
                for &j in list {
                    assert!(wide(i, j as usize, at), "{D}D: pair {i} {j} too far");
                }
            }
            exact.total_pairs()
        };
        let exact = check(&nl, &x, &at_filter);
        assert!(nl.total_pairs() > exact, "no margin");
        assert_eq!(nl.pairs_within(&x, &h), exact);
        // Moves of at most 0.0002 along each axis: the margin (0.006 or more) holds.
        for _ in 0..4 {
            for p in x.iter_mut() {
                for c in p.iter_mut() {
                    *c += 0.0002 * (r.next().unwrap() - 0.5);
                }
            }
            assert!(!nl.update(&x, &h, n, 0.2));
            assert_eq!(nl.filter_count(), 1, "{D}D: filtered again");
            check(&nl, &x, &at_filter);
        }
        // One particle moves by more than the margin: filtered (not searched) again.
        x[7][0] += 1.1 * margin;
        assert!(!nl.update(&x, &h, n, 0.2), "{D}D: searched");
        assert_eq!(nl.filter_count(), 2);
        check(&nl, &x, &x);
    }

    #[test]
    fn lists_without_ghosts_keep_a_margin_and_serve_until_it_is_used_up() {
        margin_check::<1>();
        margin_check::<2>();
        margin_check::<3>();
    }

    #[test]
    fn skin_lists_match_brute_force() {
        skin_check::<1>();
        skin_check::<2>();
        skin_check::<3>();
    }

    /// The AVX-512 pick (compress) and the portable one (a byte mask, then a pick) give the
    /// same lists, in a search and through the skin's filter, with ghosts.
    #[test]
    fn every_instruction_set_picks_the_same_lists() {
        use crate::simd::isa::{force_isa, Isa};
        fn lists<const D: usize>(isa: Isa) -> Vec<NeighborList> {
            force_isa(Some(isa));
            let (n, ghosts) = (700, 150);
            let (mut x, h, mut r) = cloud::<D>(n + ghosts, 5 + D as u64, 0.02, 0.05);
            let mut out = vec![NeighborList::build(&x, &h, n)];
            let mut nl = NeighborList::default();
            // Without the ghosts: lists with a margin, filtered with it.
            let mut bare = NeighborList::default();
            for _ in 0..3 {
                nl.update(&x, &h, n, 0.2);
                out.push(nl.clone());
                bare.update(&x[..n], &h[..n], n, 0.2);
                out.push(bare.clone());
                for p in x.iter_mut() {
                    p[0] += 0.001 * (r.next().unwrap() - 0.5);
                }
            }
            force_isa(None);
            out
        }
        // Where the CPU lacks an instruction set, `force_isa` falls back to the widest it has.
        for wide in [Isa::Avx2, Isa::Avx512] {
            assert_eq!(lists::<1>(Isa::Baseline), lists::<1>(wide), "{wide:?}");
            assert_eq!(lists::<2>(Isa::Baseline), lists::<2>(wide), "{wide:?}");
            assert_eq!(lists::<3>(Isa::Baseline), lists::<3>(wide), "{wide:?}");
        }
    }

    /// A particle far away makes the box too large for a dense table: the grid falls back
    /// to sorted keys, and the lists are still the brute-force ones, the same on every
    /// instruction set.
    #[test]
    fn a_far_flung_particle_gives_a_sparse_grid_and_the_same_lists() {
        use crate::simd::isa::{force_isa, Isa};
        // Far along the first axis (few columns of cells), or along the diagonal (in 2D and
        // 3D, too many columns as well: a binary search over all the keys).
        fn run<const D: usize>(diagonal: bool) {
            let n = 600;
            let (mut x, mut h, _) = cloud::<D>(n, 3 + D as u64, 0.03, 0.04);
            x.push(std::array::from_fn(|k| {
                if k == 0 || diagonal {
                    1.0e6
                } else {
                    0.5
                }
            }));
            h.push(0.05);
            let cell = 0.5 * SUPPORT * 0.07;
            let grid = CellGrid::with_reach(&x, cell, 2);
            assert!(
                grid.start.is_empty() && grid.keys.len() == n + 1,
                "{D}D: not sparse"
            );
            assert_eq!(
                grid.column.is_empty(),
                diagonal && D > 1,
                "{D}D, diagonal {diagonal}: the columns"
            );
            let slow = NeighborList::brute_force(&x, &h, n + 1);
            let mut picks = Vec::new();
            for isa in [Isa::Baseline, Isa::Avx2, Isa::Avx512] {
                force_isa(Some(isa));
                picks.push(NeighborList::build(&x, &h, n + 1));
                force_isa(None);
            }
            for fast in &picks {
                assert_eq!(fast, &picks[0], "{D}D: the instruction sets differ");
            }
            for i in 0..=n {
                let mut a = picks[0].of(i).to_vec();
                a.sort_unstable();
                assert_eq!(a, slow.of(i), "particle {i} in {D}D");
            }
            assert!(picks[0].of(n).is_empty());
        }
        for diagonal in [false, true] {
            run::<1>(diagonal);
            run::<2>(diagonal);
            run::<3>(diagonal);
        }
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
