//! Which vector instructions the pair loops use, chosen once at run time.
//!
//! The pair loops of both passes gather a chunk of neighbours into lanes (structure of
//! arrays) and then run branch-free arithmetic over them, which the compiler vectorises. A
//! build for the generic x86-64 target may only use SSE2 (two f64 lanes), so the lane
//! arithmetic is compiled a second and third time with AVX2 (4 lanes) and AVX-512 (8
//! lanes) enabled, and the widest the CPU has is called. The results are the same bits on
//! every path: element-wise IEEE add, multiply, divide and square root round the same way in
//! any lane width, Rust never fuses a multiply and an add on its own, and the sums over the
//! neighbours run in list order outside the vector code.
//!
//! `HUGONIOT_SIMD=baseline|avx2|avx512` narrows the choice (to compare them in
//! `hugoniot bench`); a wider set than the CPU has is refused and the widest it has is used.

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::OnceLock;

/// The lanes of the fixed-order partial sums of both passes, and of the neighbour mask: pair
/// q of a chunk goes into sum q mod LANES, and the sums are added in lane order at the end.
/// The order is fixed, so the result depends neither on the vector width the CPU has nor on
/// the thread count. 8 f64 fill one AVX-512 register.
pub const LANES: usize = 8;

/// An instruction set the lane loops are compiled for, in increasing width (`isa` compares
/// them by this order).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// The build's own target (SSE2 on generic x86-64).
    Baseline,
    /// AVX2: four f64 lanes.
    Avx2,
    /// AVX-512F: eight f64 lanes.
    Avx512,
}

impl Isa {
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "baseline",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }
}

/// The widest instruction set this CPU runs (x86-64 only; elsewhere the baseline).
fn widest() -> Isa {
    #[cfg(target_arch = "x86_64")]
    {
        // Every feature the AVX-512 path is compiled with (see `lane_dispatch!`).
        if std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512dq")
            && std::arch::is_x86_feature_detected!("avx512vl")
            && std::arch::is_x86_feature_detected!("avx2")
        {
            return Isa::Avx512;
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            return Isa::Avx2;
        }
    }
    Isa::Baseline
}

/// The first CPU feature that `isa` needs and this CPU lacks (None: the CPU runs it).
pub fn missing_feature(isa: Isa) -> Option<&'static str> {
    #[cfg(target_arch = "x86_64")]
    {
        let need: &[&'static str] = match isa {
            Isa::Baseline => &[],
            Isa::Avx2 => &["avx2"],
            Isa::Avx512 => &["avx512f", "avx512dq", "avx512vl", "avx2"],
        };
        need.iter().copied().find(|f| !match *f {
            "avx2" => std::arch::is_x86_feature_detected!("avx2"),
            "avx512f" => std::arch::is_x86_feature_detected!("avx512f"),
            "avx512dq" => std::arch::is_x86_feature_detected!("avx512dq"),
            _ => std::arch::is_x86_feature_detected!("avx512vl"),
        })
    }
    #[cfg(not(target_arch = "x86_64"))]
    match isa {
        Isa::Baseline => None,
        Isa::Avx2 => Some("avx2"),
        Isa::Avx512 => Some("avx512f"),
    }
}

/// Every instruction set, in increasing width.
pub const ALL: [Isa; 3] = [Isa::Baseline, Isa::Avx2, Isa::Avx512];

/// 0: no override; else 1 + the rank of the forced set.
static FORCED: AtomicU8 = AtomicU8::new(0);

/// Use `isa` (or, if the CPU lacks it, the widest it has) from now on in the whole process;
/// `None` goes back to the default. For tests and benchmarks that compare the paths: the
/// results are the same bits on every path, so other work running meanwhile is unaffected.
pub fn force_isa(isa: Option<Isa>) {
    FORCED.store(isa.map_or(0, |i| i as u8 + 1), Ordering::Relaxed);
}

fn widest_cached() -> Isa {
    static WIDEST: OnceLock<Isa> = OnceLock::new();
    *WIDEST.get_or_init(widest)
}

/// The instruction set the pair loops use: the widest the CPU has, or the one
/// `HUGONIOT_SIMD` (or `force_isa`) names if the CPU has it.
pub fn isa() -> Isa {
    let forced = FORCED.load(Ordering::Relaxed);
    if forced != 0 {
        let asked = match forced - 1 {
            0 => Isa::Baseline,
            1 => Isa::Avx2,
            _ => Isa::Avx512,
        };
        let best = widest_cached();
        return if asked as u8 <= best as u8 {
            asked
        } else {
            best
        };
    }
    static CHOSEN: OnceLock<Isa> = OnceLock::new();
    *CHOSEN.get_or_init(|| {
        let best = widest_cached();
        let asked = match std::env::var("HUGONIOT_SIMD").ok().as_deref() {
            Some("baseline") => Isa::Baseline,
            Some("avx2") => Isa::Avx2,
            Some("avx512") => Isa::Avx512,
            _ => best,
        };
        let rank = |i: Isa| i as u8;
        if rank(asked) <= rank(best) {
            asked
        } else {
            best
        }
    })
}

/// Defines `$name`, which calls `$body` (an `#[inline(always)]` function) compiled for the
/// instruction set `isa()` picks. The arguments are passed through unchanged.
///
/// Hand-written rather than a crate's, measured (pass 2's pair arithmetic over chunks of 64
/// lanes, f64, 3D, one thread, Zen 3, the four side by side in one process, three runs, ns a
/// pair): SSE2 baseline 41.9-42.6, this macro's AVX2 clone 19.0-19.4, `multiversion` 0.8
/// 18.9-19.6, `pulp` 0.21 `Arch::dispatch` 19.0-20.7, `wide` 0.7 `f64x4` 38-45, every one
/// the same bits. `wide` picks its instructions
/// when it is compiled (SSE2 for the generic x86-64 target: no run-time dispatch);
/// `multiversion` and `pulp` are as fast as this macro but choose the instruction set
/// themselves, so neither honours `force_isa` and `HUGONIOT_SIMD`, on which the tests of
/// every path (`vector_paths`, `reference_passes`) and `hugoniot bench` rely. The macro is
/// the two `target_feature` clones those crates would generate, and nothing else.
macro_rules! lane_dispatch {
    (
        fn $name:ident<$(const $c:ident: $ct:ty),*>($($arg:ident: $ty:ty),* $(,)?) => $body:ident
    ) => {
        #[inline(always)]
        fn $name<$(const $c: $ct),*>($($arg: $ty),*) {
            #[cfg(target_arch = "x86_64")]
            {
                // Keep in step with `widest`, which checks these before `wide` is called.
                #[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,avx")]
                fn wide<$(const $c: $ct),*>($($arg: $ty),*) {
                    $body::<$($c),*>($($arg),*)
                }
                #[target_feature(enable = "avx2,avx")]
                fn mid<$(const $c: $ct),*>($($arg: $ty),*) {
                    $body::<$($c),*>($($arg),*)
                }
                match $crate::simd::isa::isa() {
                    // SAFETY: `isa()` returns these only when the CPU reports the features.
                    $crate::simd::isa::Isa::Avx512 => unsafe { wide::<$($c),*>($($arg),*) },
                    $crate::simd::isa::Isa::Avx2 => unsafe { mid::<$($c),*>($($arg),*) },
                    $crate::simd::isa::Isa::Baseline => $body::<$($c),*>($($arg),*),
                }
            }
            #[cfg(not(target_arch = "x86_64"))]
            {
                $body::<$($c),*>($($arg),*)
            }
        }
    };
}
pub(crate) use lane_dispatch;
