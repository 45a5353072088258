//! Loops over blocks of designs compiled for the widest SIMD this CPU has, chosen at run time
//! (the binary stays baseline x86-64, as the batched kernels do).

/// A loop over a block that [`wide`] compiles for the widest SIMD.
pub(crate) trait Wide {
    /// Must be `#[inline(always)]`, so that its body is compiled with the caller's features.
    fn run(self);
}

/// Runs `job` compiled for AVX-512 (F and DQ: 64-bit multiplies and u64 → f64 conversions in
/// 8-lane registers) when the CPU has it, else for baseline x86-64. Integer arithmetic is exact
/// and floating-point operations are IEEE-rounded in every width (Rust never fuses a multiply
/// and an add), so both give the same values bit for bit.
#[inline(always)]
pub(crate) fn wide(job: impl Wide) {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx512f") && std::is_x86_feature_detected!("avx512dq") {
        // SAFETY: `wide_avx512` requires only that the CPU supports AVX-512F and AVX-512DQ,
        // both just detected on the CPU this code runs on.
        unsafe { wide_avx512(job) };
        return;
    }
    job.run();
}

/// [`Wide::run`] inlined into a function compiled with AVX-512F and DQ.
///
/// # Safety
/// The CPU must support AVX-512F and AVX-512DQ. Nothing else is required: the job is safe code.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn wide_avx512(job: impl Wide) {
    job.run();
}
