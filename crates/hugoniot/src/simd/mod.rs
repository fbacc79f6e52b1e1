//! The instruction-set specific code, in one place: run-time detection and dispatch
//! (`isa`), the per-thread scratch buffers of the lane loops (`scratch`), the AVX2 gathers
//! and transposes of the pair loops (`gather_avx2`), the pieces the AVX-512 loops share
//! (`avx512`), the neighbour pick's packed compress on AVX2 and AVX-512 (`pick_avx2`,
//! `pick_avx512`) and the denormal flush of the single-precision passes (`denormals`).
//! The neighbour search and the pair passes both use it; it uses neither.

#[cfg(target_arch = "x86_64")]
pub(crate) mod avx512;
pub(crate) mod denormals;
#[cfg(target_arch = "x86_64")]
pub(crate) mod gather_avx2;
pub mod isa;
#[cfg(target_arch = "x86_64")]
pub(crate) mod pick_avx2;
#[cfg(target_arch = "x86_64")]
pub(crate) mod pick_avx512;
pub mod scratch;

/// Neighbours per chunk of the pair loops: the length of every lane buffer.
pub(crate) const CHUNK: usize = 64;
