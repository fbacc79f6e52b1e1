//! The solver's step makes no new allocation (issue 6: no allocation in the step loop):
//! its buffers are kept from step to step, and only grow (or shrink) by a `realloc` as the
//! state changes (more ghosts as a bird spreads on a wall, longer neighbour lists as it is
//! compressed; a neighbour block's buffer is kept within a few per cent of its lists). A
//! counting allocator counts the calls of the thread that asks for it; the steps run in a
//! 1-thread rayon pool, on that pool's one worker, so every parallel loop of the step is
//! counted too.
//!
//! Measured on the 3D peer Taylor bar (mirror wall), by probes on malloc, realloc and calloc:
//! 985 allocations a step before (a `Vec` of mirror images for every particle in contact,
//! the wall samples and their copy, two scratch vectors per block of every neighbour
//! search, the ghosts' cell grid), none after.

use crate::common::load;
use crate::vector_paths::BIRD;
use hugoniot::simulation::Simulation;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    /// New allocations, and reallocations (a buffer grown or shrunk).
    static COUNT: Cell<Calls> = const { Cell::new(Calls { new: 0, resized: 0 }) };
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Calls {
    new: u64,
    resized: u64,
}

fn note(resized: bool) {
    // `try_with`: a thread being torn down has no locals left, and is not counted.
    let on = COUNTING.try_with(|c| c.get()).unwrap_or(false);
    if on {
        let _ = COUNT.try_with(|c| {
            let mut n = c.get();
            if resized {
                n.resized += 1;
            } else {
                n.new += 1;
            }
            c.set(n)
        });
    }
}

// SAFETY: every call is passed on to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(false);
        System.alloc(layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note(false);
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(true);
        System.realloc(ptr, layout, new_size)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The allocator calls of this thread while `f` runs.
fn allocations(f: impl FnOnce()) -> Calls {
    COUNT.with(|c| c.set(Calls { new: 0, resized: 0 }));
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    COUNT.with(|c| c.get())
}

/// `warm` steps (the buffers grow to their size), then the allocator calls of the next
/// `steps` steps, all on a 1-thread pool; and the particles in contact with a wall then.
/// The allocations of `steps` steps after `warm`, the particles in contact with a wall at
/// the end, and the neighbour lists searched again one by one in the steps measured (the
/// refresh of `NeighborList::refresh`).
fn allocations_per_step<const D: usize>(
    text: &str,
    warm: usize,
    steps: usize,
) -> (Calls, usize, u64) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = Simulation::<D>::new(&load(text)).unwrap();
        let step = |sim: &mut Simulation<D>| {
            let dt = sim.dt_stable;
            sim.advance(dt)
                .unwrap_or_else(|e| panic!("unstable: {e:?}"));
        };
        for _ in 0..warm {
            step(&mut sim);
        }
        let refreshed = sim.sph.neighbors.refreshed_count();
        let n = allocations(|| {
            for _ in 0..steps {
                step(&mut sim);
            }
        });
        let contacts = sim.contact.samples.iter().map(|s| s.contacts).sum();
        (n, contacts, sim.sph.neighbors.refreshed_count() - refreshed)
    })
}

/// `vector_paths`' quarter bird on a mirror wall with two symmetry planes (ghosts of both
/// kinds, the wall gauge with every mirror image), variable h; `skin` 0 searches at every
/// step.
fn bird(skin: f64) -> String {
    let with_skin = format!("variable_h = true\nneighbour_skin = {skin}\n");
    assert!(BIRD.contains("variable_h = true\n"));
    BIRD.replace("variable_h = true\n", &with_skin)
}

#[test]
fn a_bird_on_a_mirror_wall_steps_without_allocating() {
    for skin in [0.0, 0.1] {
        let (n, contacts, _) = allocations_per_step::<3>(&bird(skin), 20, 30);
        println!("skin {skin}: {n:?} in 30 steps, {contacts} particles in contact");
        assert!(contacts > 0, "the test must run with the bird on the wall");
        assert_eq!(n.new, 0, "skin {skin}: {n:?} in 30 steps");
        assert!(n.resized < 10, "skin {skin}: {n:?} in 30 steps");
    }
}

/// 2D plane strain: a steel block with strength on a penalty wall, with the artificial
/// stress (its tensor field is rebuilt at every evaluation) and XSPH. No ghosts: its
/// lists are refreshed (searched again one by one where the block deforms).
#[test]
fn a_block_on_a_penalty_wall_with_artificial_stress_steps_without_allocating() {
    let text = r#"
dimension = 2
[time]
end = 1.0e-4
cfl = 0.3
[sph]
h_factor = 1.3
xsph = 0.5
artificial_stress = { epsilon = 0.3, n = 4 }
[[bodies]]
name = "block"
material = "steel_4340"
shape = { box = { min = [-2.0e-3, 1.0e-4], max = [2.0e-3, 4.0e-3] } }
spacing = 2.5e-4
velocity = [0.0, -200.0]
[[walls]]
name = "plate"
point = [0.0, 0.0]
normal = [0.0, 1.0]
contact = { model = "penalty" }
"#;
    let (n, contacts, refreshed) = allocations_per_step::<2>(text, 40, 30);
    println!("{n:?} in 30 steps, {contacts} particles in contact, {refreshed} lists refreshed");
    assert!(contacts > 0, "the test must run with the block on the wall");
    // No ghosts: the lists are searched again only where the block deforms, and those
    // steps must not allocate either.
    assert!(refreshed > 0, "the test must run the neighbour refresh");
    assert_eq!(n.new, 0, "{n:?} in 30 steps");
    assert!(n.resized < 10, "{n:?} in 30 steps");
}
