//! The batched driver: input columns in, a block of designs at a time, on the widest
//! instruction set of the running CPU.

use crate::*;

/// Outcome of one design of a batched call: its number of real roots and its flags, with the
/// meaning of the fields of [`Solution`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[repr(transparent)]
pub struct DesignStatus(u8);

impl DesignStatus {
    const ROOTS: u8 = 0b11;
    const COMPLEX_ROOTS: u8 = 1 << 2;
    const SINGULAR: u8 = 1 << 3;
    const NON_FINITE_INPUT: u8 = 1 << 4;

    /// Real roots reported for this design (0, 1 or 2), as [`Solution::n_roots`].
    pub const fn n_roots(self) -> usize {
        (self.0 & Self::ROOTS) as usize
    }

    /// As [`Solution::complex_roots`].
    pub const fn complex_roots(self) -> bool {
        self.0 & Self::COMPLEX_ROOTS != 0
    }

    /// As [`Solution::singular`].
    pub const fn singular(self) -> bool {
        self.0 & Self::SINGULAR != 0
    }

    /// An input of this design is NaN or infinite (the scalar entry point returns
    /// [`KernelError::NonFiniteInput`]); nothing was solved.
    pub const fn non_finite_input(self) -> bool {
        self.0 & Self::NON_FINITE_INPUT != 0
    }

    pub fn of(valid: [bool; 2], complex: bool, singular: bool, finite_input: bool) -> Self {
        if !finite_input {
            return Self(Self::NON_FINITE_INPUT);
        }
        let mut s = u8::from(valid[0]) + u8::from(valid[1]);
        if complex {
            s |= Self::COMPLEX_ROOTS;
        }
        if singular {
            s |= Self::SINGULAR;
        }
        Self(s)
    }
}

/// Caller-provided outputs of a batched kernel for `n = status.len()` designs, structure of
/// arrays. Entries of roots that do not exist (beyond [`DesignStatus::n_roots`]) are 0.
pub struct BatchOutput<'a> {
    /// λ (rad²/s²) of root r (0 or 1, ascending) of design d at `[r * n + d]`; length 2n.
    pub lambda_rad2_per_s2: &'a mut [f64],
    /// Location j (metres, Γ_TRA, in the order of [`KernelInfo::solved`]) of root r of
    /// design d at `[(r * n_solved + j) * n + d]`; length 2 · n_solved · n.
    pub positions_m: &'a mut [f64],
    /// One per design.
    pub status: &'a mut [DesignStatus],
}

/// Batched entry point: one input column per name in [`KernelInfo::inputs`], each holding one
/// value per design, and the outputs. Results equal those of [`KernelInfo::eval`] design by
/// design, bit for bit, on every instruction set.
pub type BatchFn = fn(&[&[f64]], &mut BatchOutput<'_>) -> Result<(), KernelError>;

/// [`BatchFn`] on a chosen instruction set (an error if this CPU does not have it).
pub type BatchOnFn = fn(&[&[f64]], &mut BatchOutput<'_>, InstructionSet) -> Result<(), KernelError>;

/// The columns as an array once every slice has the length its layout asks for.
pub(crate) fn check_batch<'c, const NP: usize, const N: usize>(
    columns: &'c [&'c [f64]],
    out: &BatchOutput<'_>,
) -> Result<&'c [&'c [f64]; NP], KernelError> {
    let columns: &[&[f64]; NP] = columns.try_into().map_err(|_| KernelError::InputLength {
        expected: NP,
        got: columns.len(),
    })?;
    let n = out.status.len();
    let check = |slice: &'static str, expected: usize, got: usize| {
        if expected == got {
            Ok(())
        } else {
            Err(KernelError::BatchLength {
                slice,
                expected,
                got,
            })
        }
    };
    for column in columns {
        check("input column", n, column.len())?;
    }
    check("lambda_rad2_per_s2", 2 * n, out.lambda_rad2_per_s2.len())?;
    check("positions_m", 2 * N * n, out.positions_m.len())?;
    Ok(columns)
}

/// A kernel (exact-condition or least-squares) with NP inputs and N solved locations as one
/// lane-generic function, for the batched driver. A trait rather than a closure: a static call to an
/// `#[inline(always)]` method is inlined into the AVX2 copy of the driver, so the kernel's
/// arithmetic is compiled with the driver's target features.
pub trait AffineLanes<const NP: usize, const N: usize> {
    fn lanes<V: Lane>(p: &[V; NP]) -> AffineRoots<V, N>;

    /// What a block may take over from the previous block of the same batched call.
    type Memo<B: Block>: Default;

    /// [`AffineLanes::lanes`] on a block, bitwise the same result, where the kernel can reuse
    /// work of the previous block (`memo`). The default reuses nothing.
    #[inline(always)]
    fn block_lanes<B: Block>(p: &[B; NP], memo: &mut Self::Memo<B>) -> AffineRoots<B, N> {
        let _ = memo;
        Self::lanes(p)
    }
}

/// A least-squares kernel's first solve (the reduced normal equations L^T L p = −L^T c(λ),
/// Appendix A) for one block with its system: in a sweep over locations and stiffnesses the
/// system (inertia of the powertrain and r_g1,g2 only) is the same in every block, and the
/// same system gives the same solution bit for bit, so a block whose system has the previous
/// block's bits takes its solution.
pub struct ReducedSolve<B: Block, const M: usize> {
    pub g: [[B; M]; M],
    pub h: [[B; 2]; M],
    pub solution: [[B; 2]; M],
    pub regular: B::Mask,
}

impl<B: Block, const M: usize> ReducedSolve<B, M> {
    /// Whether this solve's system has the bits of `g`, `h` in every entry and lane.
    #[inline(always)]
    pub fn solves(&self, g: &[[B; M]; M], h: &[[B; 2]; M]) -> bool {
        let mut same = true;
        for i in 0..M {
            for j in 0..M {
                same &= self.g[i][j].same_bits(g[i][j]);
            }
            for j in 0..2 {
                same &= self.h[i][j].same_bits(h[i][j]);
            }
        }
        same
    }
}

/// Runs kernel `K` over the designs in blocks of `B::LANES` and one by one over the rest;
/// both use the same lane-generic code, so every design gets the scalar kernel's result.
/// Lanes whose inputs are not all finite are reported as such, with zero outputs.
#[inline(always)]
pub(crate) fn batch_blocks<const NP: usize, const N: usize, K: AffineLanes<NP, N>, B: Block>(
    columns: &[&[f64]; NP],
    out: &mut BatchOutput<'_>,
) {
    let n = out.status.len();
    let full = n - n % B::LANES;
    let zero = B::splat(0.0);
    let mut memo = K::Memo::<B>::default();
    for d0 in (0..full).step_by(B::LANES) {
        let mut p = [zero; NP];
        let mut finite = B::mask(true);
        for (v, column) in p.iter_mut().zip(columns) {
            *v = B::load(column, d0);
            finite = finite & v.is_finite();
        }
        let roots = K::block_lanes::<B>(&p, &mut memo);
        for r in 0..2 {
            let keep = finite & roots.valid[r];
            B::select(keep, roots.lambda[r], zero).store(out.lambda_rad2_per_s2, r * n + d0);
            for j in 0..N {
                B::select(keep, roots.x[r][j], zero).store(out.positions_m, (r * N + j) * n + d0);
            }
        }
        for l in 0..B::LANES {
            if let Some(status) = out.status.get_mut(d0 + l) {
                *status = DesignStatus::of(
                    [B::lane(roots.valid[0], l), B::lane(roots.valid[1], l)],
                    B::lane(roots.complex, l),
                    B::lane(roots.singular, l),
                    B::lane(finite, l),
                );
            }
        }
    }
    for d in full..n {
        let mut p = [0.0; NP];
        let mut finite = true;
        for (v, column) in p.iter_mut().zip(columns) {
            if let Some(value) = column.get(d) {
                *v = *value;
            }
            finite &= v.is_finite();
        }
        let roots = K::lanes::<f64>(&p);
        for r in 0..2 {
            let keep = finite && roots.valid[r];
            if let Some(slot) = out.lambda_rad2_per_s2.get_mut(r * n + d) {
                *slot = if keep { roots.lambda[r] } else { 0.0 };
            }
            for j in 0..N {
                if let Some(slot) = out.positions_m.get_mut((r * N + j) * n + d) {
                    *slot = if keep { roots.x[r][j] } else { 0.0 };
                }
            }
        }
        if let Some(status) = out.status.get_mut(d) {
            *status = DesignStatus::of(roots.valid, roots.complex, roots.singular, finite);
        }
    }
}

/// [`batch_blocks`] compiled for AVX2 and FMA, a block of designs in one 4-lane register.
///
/// # Safety
/// The CPU must support AVX2 and FMA. Nothing else is required: the body is safe code.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
pub(crate) unsafe fn batch_blocks_avx2<const NP: usize, const N: usize, K: AffineLanes<NP, N>>(
    columns: &[&[f64]; NP],
    out: &mut BatchOutput<'_>,
) {
    batch_blocks::<NP, N, K, F64x4>(columns, out);
}

/// [`batch_blocks`] compiled for AVX-512 (a block of designs is one 8-lane register).
///
/// # Safety
/// The CPU must support AVX-512F. Nothing else is required: the body is safe code.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
pub(crate) unsafe fn batch_blocks_avx512<const NP: usize, const N: usize, K: AffineLanes<NP, N>>(
    columns: &[&[f64]; NP],
    out: &mut BatchOutput<'_>,
) {
    batch_blocks::<NP, N, K, F64x8>(columns, out);
}

/// The instruction sets a batched kernel is compiled for. The binary assumes only baseline
/// x86-64; the AVX paths are taken only where the CPU is detected to have them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InstructionSet {
    /// SSE2: blocks of 2 designs (any x86-64; the only path on other architectures).
    Baseline,
    /// AVX2 and FMA: blocks of 4 designs.
    Avx2Fma,
    /// AVX-512F: blocks of 8 designs.
    Avx512F,
}

impl InstructionSet {
    pub const ALL: [InstructionSet; 3] = [
        InstructionSet::Baseline,
        InstructionSet::Avx2Fma,
        InstructionSet::Avx512F,
    ];

    /// Designs per block.
    pub const fn lanes(self) -> usize {
        match self {
            InstructionSet::Baseline => 2,
            InstructionSet::Avx2Fma => 4,
            InstructionSet::Avx512F => 8,
        }
    }

    /// Whether this CPU can run the path.
    pub fn is_available(self) -> bool {
        match self {
            InstructionSet::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            InstructionSet::Avx2Fma => {
                std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
            }
            #[cfg(target_arch = "x86_64")]
            InstructionSet::Avx512F => std::is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The widest path this CPU can run: what [`KernelInfo::eval_batch`] uses.
    pub fn best() -> Self {
        [InstructionSet::Avx512F, InstructionSet::Avx2Fma]
            .into_iter()
            .find(|s| s.is_available())
            .unwrap_or(InstructionSet::Baseline)
    }
}

/// Checks the shapes, then runs the blocks on instruction set `isa` if this CPU has it.
#[inline(always)]
pub fn dispatch_batch<const NP: usize, const N: usize, K: AffineLanes<NP, N>>(
    columns: &[&[f64]],
    out: &mut BatchOutput<'_>,
    isa: InstructionSet,
) -> Result<(), KernelError> {
    let columns = check_batch::<NP, N>(columns, out)?;
    if !isa.is_available() {
        return Err(KernelError::UnavailableInstructionSet(isa));
    }
    match isa {
        InstructionSet::Baseline => batch_blocks::<NP, N, K, F64x2>(columns, out),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `batch_blocks_avx2` requires only that the CPU supports AVX2 and FMA, and
        // `is_available` has just detected both on the CPU this code runs on.
        InstructionSet::Avx2Fma => unsafe { batch_blocks_avx2::<NP, N, K>(columns, out) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `batch_blocks_avx512` requires only that the CPU supports AVX-512F, and
        // `is_available` has just detected it on the CPU this code runs on.
        InstructionSet::Avx512F => unsafe { batch_blocks_avx512::<NP, N, K>(columns, out) },
        #[cfg(not(target_arch = "x86_64"))]
        _ => return Err(KernelError::UnavailableInstructionSet(isa)),
    }
    Ok(())
}
