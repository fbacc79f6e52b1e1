//! Denormal f32 flushed to zero while a pass runs (`FlushDenormals`), for the
//! single-precision passes (`physics::mixed`).

/// Denormal f32 flushed to zero (the MXCSR's flush-to-zero and denormals-are-zero bits)
/// on this thread while the value lives, the thread's setting restored when it is
/// dropped. The passes hold one for each of rayon's pieces of work (`for_each_init`: the
/// particles of a piece run in sequence, no other work runs on the thread meanwhile).
///
/// Where velocity differences are tiny (ahead of a wave), products such as mu^2 can fall
/// below 1e-38, into the denormals, whose arithmetic is slow: without the flush impact-3d
/// ran 6% slower on Zen 3. A value that small is zero for every purpose here (the largest pair terms are
/// 1e40 times larger); flushing it changes nothing else, on every thread alike, so the
/// bits still do not depend on the thread count or the instruction set. (Compiled code
/// assumes IEEE denormals only in its constants, which here are far from denormal.)
pub(crate) struct FlushDenormals(#[allow(dead_code)] u32);

impl FlushDenormals {
    /// The MXCSR's FTZ (bit 15) and DAZ (bit 6).
    const BITS: u32 = 0x8040;

    pub(crate) fn on() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            let mut old = 0u32;
            // SAFETY: stmxcsr stores the 4-byte MXCSR at the address given, a local u32.
            unsafe {
                std::arch::asm!("stmxcsr [{}]", in(reg) &mut old, options(nostack, preserves_flags))
            };
            let new = old | Self::BITS;
            // SAFETY: ldmxcsr loads the MXCSR from a valid u32; the bits set are FTZ and
            // DAZ only (no exception unmasked, the rounding mode as it was).
            unsafe {
                std::arch::asm!("ldmxcsr [{}]", in(reg) &new, options(nostack, readonly, preserves_flags))
            };
            FlushDenormals(old)
        }
        #[cfg(not(target_arch = "x86_64"))]
        FlushDenormals(0)
    }
}

impl Drop for FlushDenormals {
    fn drop(&mut self) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the MXCSR as it was before `on` (a valid value read from it).
        unsafe {
            std::arch::asm!("ldmxcsr [{}]", in(reg) &self.0, options(nostack, readonly, preserves_flags))
        };
    }
}
