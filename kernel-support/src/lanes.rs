//! Lane arithmetic: one design (`f64`) or a block of designs (SSE2, AVX2, AVX-512 registers).

/// The arithmetic of the kernels of `KERNELS`, written once for one design (`f64`) and for
/// a block of designs (`F64x2`, `F64x4`, `F64x8`: one design per lane). The scalar and the batched kernel run
/// the same operations in the same order, so their results are bitwise identical (Rust never
/// contracts a·b + c into a fused multiply-add). Decisions are masks and selects, never
/// branches, so that the block code stays straight-line and vectorises.
pub trait Lane:
    Copy
    + core::ops::Add<Output = Self>
    + core::ops::Sub<Output = Self>
    + core::ops::Mul<Output = Self>
    + core::ops::Div<Output = Self>
    + core::ops::Neg<Output = Self>
{
    type Mask: Copy
        + core::ops::BitAnd<Output = Self::Mask>
        + core::ops::BitOr<Output = Self::Mask>
        + core::ops::Not<Output = Self::Mask>;
    fn splat(v: f64) -> Self;
    fn mask(v: bool) -> Self::Mask;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    /// The magnitude of `self` with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    /// `self > other`; false when either is NaN.
    fn gt(self, other: Self) -> Self::Mask;
    /// `self < other`; false when either is NaN.
    fn lt(self, other: Self) -> Self::Mask;
    /// `self != other`; true when either is NaN.
    fn ne(self, other: Self) -> Self::Mask;
    fn is_finite(self) -> Self::Mask;
    /// `a` where `m` holds, `b` elsewhere.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
}

impl Lane for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn mask(v: bool) -> bool {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn ne(self, other: Self) -> bool {
        self != other
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
}

#[inline(always)]
pub(crate) fn flag(v: bool) -> u64 {
    if v { u64::MAX } else { 0 }
}

/// A block of designs as the batched driver loads and stores it: one design per lane.
pub trait Block: Lane {
    const LANES: usize;
    /// `slice[start..start + LANES]`, zeros where the slice is shorter.
    fn load(slice: &[f64], start: usize) -> Self;
    /// Writes the lanes to `slice[start..start + LANES]` where the slice is long enough.
    fn store(self, slice: &mut [f64], start: usize);
    /// Whether `m` holds in lane `l`.
    fn lane(m: Self::Mask, l: usize) -> bool;
    /// Whether every lane of `self` has the bits of the same lane of `other` (not `==`: NaN
    /// equals itself here, and −0 differs from +0).
    fn same_bits(self, other: Self) -> bool;
}

/// A block type of `$lanes` f64 and its mask type, all bits set where the flag holds (the
/// layout of vector compare results, so that selects become bitwise blends). Operations are
/// plain loops over the lanes that the compiler turns into vector instructions once inlined;
/// no closures, since a closure is a function of its own, compiled without the target
/// features of the AVX drivers.
macro_rules! lane_block {
    ($ty:ident, $mask:ident, $lanes:literal, $align:literal) => {
        #[derive(Debug, Clone, Copy, PartialEq)]
        #[repr(align($align))]
        pub(crate) struct $ty([f64; $lanes]);

        #[derive(Debug, Clone, Copy, PartialEq)]
        #[repr(align($align))]
        pub(crate) struct $mask([u64; $lanes]);

        lane_block!(@op $ty, Add, add, +, $lanes);
        lane_block!(@op $ty, Sub, sub, -, $lanes);
        lane_block!(@op $ty, Mul, mul, *, $lanes);
        lane_block!(@op $ty, Div, div, /, $lanes);
        lane_block!(@op $mask, BitAnd, bitand, &, $lanes);
        lane_block!(@op $mask, BitOr, bitor, |, $lanes);

        impl core::ops::Neg for $ty {
            type Output = $ty;
            #[inline(always)]
            fn neg(self) -> $ty {
                let mut r = self;
                for l in 0..$lanes {
                    r.0[l] = -self.0[l];
                }
                r
            }
        }

        impl core::ops::Not for $mask {
            type Output = $mask;
            #[inline(always)]
            fn not(self) -> $mask {
                let mut r = self;
                for l in 0..$lanes {
                    r.0[l] = !self.0[l];
                }
                r
            }
        }

        impl Lane for $ty {
            type Mask = $mask;
            #[inline(always)]
            fn splat(v: f64) -> Self {
                $ty([v; $lanes])
            }
            #[inline(always)]
            fn mask(v: bool) -> $mask {
                $mask([flag(v); $lanes])
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                let mut r = self;
                for l in 0..$lanes {
                    r.0[l] = self.0[l].sqrt();
                }
                r
            }
            #[inline(always)]
            fn abs(self) -> Self {
                let mut r = self;
                for l in 0..$lanes {
                    r.0[l] = self.0[l].abs();
                }
                r
            }
            #[inline(always)]
            fn copysign(self, sign: Self) -> Self {
                let mut r = self;
                for l in 0..$lanes {
                    r.0[l] = self.0[l].copysign(sign.0[l]);
                }
                r
            }
            #[inline(always)]
            fn gt(self, other: Self) -> $mask {
                lane_block!(@compare self, other, >, $mask, $lanes)
            }
            #[inline(always)]
            fn lt(self, other: Self) -> $mask {
                lane_block!(@compare self, other, <, $mask, $lanes)
            }
            #[inline(always)]
            fn ne(self, other: Self) -> $mask {
                lane_block!(@compare self, other, !=, $mask, $lanes)
            }
            #[inline(always)]
            fn is_finite(self) -> $mask {
                let mut m = $mask([0; $lanes]);
                for l in 0..$lanes {
                    m.0[l] = flag(self.0[l].is_finite());
                }
                m
            }
            /// A bitwise blend: exactly `a` or `b` in every lane, as the scalar `if`.
            #[inline(always)]
            fn select(m: $mask, a: Self, b: Self) -> Self {
                let mut r = b;
                for l in 0..$lanes {
                    r.0[l] =
                        f64::from_bits((a.0[l].to_bits() & m.0[l]) | (b.0[l].to_bits() & !m.0[l]));
                }
                r
            }
        }

        impl Block for $ty {
            const LANES: usize = $lanes;
            #[inline(always)]
            fn load(slice: &[f64], start: usize) -> Self {
                match slice.get(start..).and_then(|s| s.first_chunk::<$lanes>()) {
                    Some(values) => $ty(*values),
                    None => $ty([0.0; $lanes]),
                }
            }
            #[inline(always)]
            fn store(self, slice: &mut [f64], start: usize) {
                if let Some(block) = slice
                    .get_mut(start..)
                    .and_then(|s| s.first_chunk_mut::<$lanes>())
                {
                    *block = self.0;
                }
            }
            #[inline(always)]
            fn lane(m: $mask, l: usize) -> bool {
                m.0[l] != 0
            }
            #[inline(always)]
            fn same_bits(self, other: Self) -> bool {
                let mut differ = 0;
                for l in 0..$lanes {
                    differ |= self.0[l].to_bits() ^ other.0[l].to_bits();
                }
                differ == 0
            }
        }
    };
    (@op $ty:ident, $trait:ident, $method:ident, $op:tt, $lanes:literal) => {
        impl core::ops::$trait for $ty {
            type Output = $ty;
            #[inline(always)]
            fn $method(self, other: $ty) -> $ty {
                let mut r = self;
                for l in 0..$lanes {
                    r.0[l] = self.0[l] $op other.0[l];
                }
                r
            }
        }
    };
    (@compare $a:expr, $b:expr, $op:tt, $mask:ident, $lanes:literal) => {{
        let (a, b) = ($a, $b);
        let mut m = $mask([0; $lanes]);
        for l in 0..$lanes {
            m.0[l] = flag(a.0[l] $op b.0[l]);
        }
        m
    }};
}

// One SSE2 register (baseline x86-64) and one AVX-512 register; the AVX2 block is below.
lane_block!(F64x2, M2, 2, 16);
#[cfg(target_arch = "x86_64")]
lane_block!(F64x8, M8, 8, 64);

#[cfg(target_arch = "x86_64")]
pub(crate) use avx2_block::F64x4;

/// The AVX2 block as one `__m256d` per value, each lane operation one vector instruction.
/// Written with `lane_block!` (four-element arrays), the optimiser splits every value into its
/// four lanes and vectorises the kernel again with the SLP vectoriser, which packs lanes of
/// different values together and adds shuffles and spills: 1.4× slower on Zen 3 for the
/// Example II kernel (DEVELOPERS.md, "The Example II kernel at this CPU's bound"). Every
/// operation is the IEEE operation of the scalar `f64` path, lane by lane (the same rounding,
/// the same NaN and signed-zero rules), so results stay bitwise those of the scalar kernel.
///
/// Safety: the intrinsics below need AVX (a subset of AVX2), which the compiler cannot check
/// inside these methods. `F64x4` and `M4` are used only by the AVX2 drivers
/// (`batch_blocks_avx2`, `template_blocks_avx2`), which `dispatch_batch` and
/// `dispatch_template_batch` enter after detecting AVX2 and FMA on the running CPU; no other
/// code of this file names them.
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2_block {
    use super::{Block, Lane};
    use core::arch::x86_64::{
        __m256d, _CMP_GT_OQ, _CMP_LT_OQ, _CMP_NEQ_UQ, _mm256_add_pd, _mm256_and_pd,
        _mm256_andnot_pd, _mm256_blendv_pd, _mm256_castpd_si256, _mm256_castsi256_pd,
        _mm256_cmp_pd, _mm256_div_pd, _mm256_loadu_pd, _mm256_movemask_pd, _mm256_mul_pd,
        _mm256_or_pd, _mm256_set1_epi64x, _mm256_set1_pd, _mm256_sqrt_pd, _mm256_storeu_pd,
        _mm256_sub_pd, _mm256_testz_si256, _mm256_xor_pd,
    };

    #[derive(Debug, Clone, Copy)]
    pub(crate) struct F64x4(__m256d);

    /// All bits set in a lane where the flag holds (the layout of vector compare results).
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct M4(__m256d);

    macro_rules! binary {
        ($ty:ident, $trait:ident, $method:ident, $intrinsic:ident) => {
            impl core::ops::$trait for $ty {
                type Output = $ty;
                #[inline(always)]
                fn $method(self, other: $ty) -> $ty {
                    // SAFETY: AVX is available wherever these types are used (module docs).
                    $ty(unsafe { $intrinsic(self.0, other.0) })
                }
            }
        };
    }
    binary!(F64x4, Add, add, _mm256_add_pd);
    binary!(F64x4, Sub, sub, _mm256_sub_pd);
    binary!(F64x4, Mul, mul, _mm256_mul_pd);
    binary!(F64x4, Div, div, _mm256_div_pd);
    binary!(M4, BitAnd, bitand, _mm256_and_pd);
    binary!(M4, BitOr, bitor, _mm256_or_pd);

    /// -0.0 in every lane: the sign bits.
    #[inline(always)]
    fn sign_bits() -> __m256d {
        // SAFETY: AVX is available wherever these types are used (module docs).
        unsafe { _mm256_set1_pd(-0.0) }
    }

    #[inline(always)]
    fn all_bits(v: bool) -> __m256d {
        // SAFETY: AVX is available wherever these types are used (module docs).
        unsafe { _mm256_castsi256_pd(_mm256_set1_epi64x(if v { -1 } else { 0 })) }
    }

    impl core::ops::Neg for F64x4 {
        type Output = F64x4;
        /// The sign bit flipped, as `-x` on `f64`.
        #[inline(always)]
        fn neg(self) -> F64x4 {
            // SAFETY: AVX is available wherever these types are used (module docs).
            F64x4(unsafe { _mm256_xor_pd(self.0, sign_bits()) })
        }
    }

    impl core::ops::Not for M4 {
        type Output = M4;
        #[inline(always)]
        fn not(self) -> M4 {
            // SAFETY: AVX is available wherever these types are used (module docs).
            M4(unsafe { _mm256_xor_pd(self.0, all_bits(true)) })
        }
    }

    impl Lane for F64x4 {
        type Mask = M4;
        #[inline(always)]
        fn splat(v: f64) -> Self {
            // SAFETY: AVX is available wherever these types are used (module docs).
            F64x4(unsafe { _mm256_set1_pd(v) })
        }
        #[inline(always)]
        fn mask(v: bool) -> M4 {
            M4(all_bits(v))
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            // SAFETY: AVX is available wherever these types are used (module docs).
            F64x4(unsafe { _mm256_sqrt_pd(self.0) })
        }
        /// The sign bit cleared, as `f64::abs`.
        #[inline(always)]
        fn abs(self) -> Self {
            // SAFETY: AVX is available wherever these types are used (module docs).
            F64x4(unsafe { _mm256_andnot_pd(sign_bits(), self.0) })
        }
        #[inline(always)]
        fn copysign(self, sign: Self) -> Self {
            let s = sign_bits();
            // SAFETY: AVX is available wherever these types are used (module docs).
            F64x4(unsafe { _mm256_or_pd(_mm256_andnot_pd(s, self.0), _mm256_and_pd(s, sign.0)) })
        }
        /// Ordered and quiet: false where either is NaN, as `>`.
        #[inline(always)]
        fn gt(self, other: Self) -> M4 {
            // SAFETY: AVX is available wherever these types are used (module docs).
            M4(unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, other.0) })
        }
        #[inline(always)]
        fn lt(self, other: Self) -> M4 {
            // SAFETY: AVX is available wherever these types are used (module docs).
            M4(unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, other.0) })
        }
        /// Unordered: true where either is NaN, as `!=`.
        #[inline(always)]
        fn ne(self, other: Self) -> M4 {
            // SAFETY: AVX is available wherever these types are used (module docs).
            M4(unsafe { _mm256_cmp_pd::<_CMP_NEQ_UQ>(self.0, other.0) })
        }
        /// |x| < ∞ (false for NaN), as `f64::is_finite`.
        #[inline(always)]
        fn is_finite(self) -> M4 {
            // SAFETY: AVX is available wherever these types are used (module docs).
            M4(unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.abs().0, _mm256_set1_pd(f64::INFINITY)) })
        }
        /// `a` where the mask's lane is set: exactly `a` or `b`, as the scalar `if`.
        #[inline(always)]
        fn select(m: M4, a: Self, b: Self) -> Self {
            // SAFETY: AVX is available wherever these types are used (module docs).
            F64x4(unsafe { _mm256_blendv_pd(b.0, a.0, m.0) })
        }
    }

    impl Block for F64x4 {
        const LANES: usize = 4;
        #[inline(always)]
        fn load(slice: &[f64], start: usize) -> Self {
            match slice.get(start..).and_then(|s| s.first_chunk::<4>()) {
                // SAFETY: AVX is available wherever these types are used (module docs), and
                // the pointer is that of four readable f64 (unaligned loads allowed).
                Some(values) => F64x4(unsafe { _mm256_loadu_pd(values.as_ptr()) }),
                None => Self::splat(0.0),
            }
        }
        #[inline(always)]
        fn store(self, slice: &mut [f64], start: usize) {
            if let Some(block) = slice
                .get_mut(start..)
                .and_then(|s| s.first_chunk_mut::<4>())
            {
                // SAFETY: AVX is available wherever these types are used (module docs), and
                // the pointer is that of four writable f64 (unaligned stores allowed).
                unsafe { _mm256_storeu_pd(block.as_mut_ptr(), self.0) }
            }
        }
        #[inline(always)]
        fn lane(m: M4, l: usize) -> bool {
            // SAFETY: AVX is available wherever these types are used (module docs).
            let bits = unsafe { _mm256_movemask_pd(m.0) };
            (bits >> l) & 1 != 0
        }
        #[inline(always)]
        fn same_bits(self, other: Self) -> bool {
            // SAFETY: AVX is available wherever these types are used (module docs).
            unsafe {
                let differ = _mm256_castpd_si256(_mm256_xor_pd(self.0, other.0));
                _mm256_testz_si256(differ, differ) == 1
            }
        }
    }
}
