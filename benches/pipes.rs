//! The machine figures behind the batched kernels' lower bound (`generated/DERIVATION.md` §7,
//! DEVELOPERS.md "The Example II kernel at this CPU's bound"): the clock, from a chain of
//! dependent integer additions (one cycle each), and the throughput of the AVX2 instructions the
//! kernels compile to, each from a loop of independent instructions, alone and in pairs (two
//! kinds that share pipes run at the rate of one; on separate pipes, at the sum of both).
//! `cargo bench --bench pipes` prints cycles per instruction; nothing is asserted.

#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::arch::asm;
    use std::time::Instant;

    const ITERATIONS: u64 = 20_000_000;

    /// Best of seven runs of `f`, in nanoseconds per instruction of its loop body.
    fn ns_per_instruction(per_iteration: f64, f: impl Fn()) -> f64 {
        (0..7)
            .map(|_| {
                let start = Instant::now();
                f();
                start.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
            * 1e9
            / (ITERATIONS as f64 * per_iteration)
    }

    /// Ten instructions per iteration: `$a` and `$b` alternating, reading ymm13–15 only and
    /// writing ymm0 and ymm1, so that no instruction waits for another.
    macro_rules! pair {
        ($a:literal, $b:literal) => {
            || {
                // SAFETY: register-only AVX instructions on clobbered registers; `run` is
                // entered only where AVX2 and FMA were detected.
                unsafe {
                    asm!(
                        "vxorpd ymm13, ymm13, ymm13",
                        "vxorpd ymm14, ymm14, ymm14",
                        "vxorpd ymm15, ymm15, ymm15",
                        "2:",
                        $a, $b, $a, $b, $a, $b, $a, $b, $a, $b,
                        "dec {n}",
                        "jnz 2b",
                        n = inout(reg) ITERATIONS => _,
                        out("ymm0") _, out("ymm1") _, out("ymm13") _, out("ymm14") _,
                        out("ymm15") _,
                        options(nomem, nostack),
                    )
                }
            }
        };
    }

    /// Four independent divider instructions per iteration, writing ymm0–3 from ymm14, ymm15.
    macro_rules! divider {
        ($a:literal, $b:literal, $c:literal, $d:literal) => {
            || {
                // SAFETY: as for `pair!`; the operands are finite, nonzero numbers.
                unsafe {
                    asm!(
                        "vbroadcastsd ymm15, xmm15",
                        "vbroadcastsd ymm14, xmm14",
                        "2:",
                        $a, $b, $c, $d,
                        "dec {n}",
                        "jnz 2b",
                        n = inout(reg) ITERATIONS => _,
                        out("ymm0") _, out("ymm1") _, out("ymm2") _, out("ymm3") _,
                        inout("xmm14") 1.5f64 => _, inout("xmm15") 3.0f64 => _,
                        options(nomem, nostack),
                    )
                }
            }
        };
    }

    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn run() {
        let cycle_ns = ns_per_instruction(20.0, || {
            // SAFETY: integer additions on a clobbered register.
            unsafe {
                asm!(
                    "2:",
                    "add {a}, 1", "add {a}, 1", "add {a}, 1", "add {a}, 1", "add {a}, 1",
                    "add {a}, 1", "add {a}, 1", "add {a}, 1", "add {a}, 1", "add {a}, 1",
                    "add {a}, 1", "add {a}, 1", "add {a}, 1", "add {a}, 1", "add {a}, 1",
                    "add {a}, 1", "add {a}, 1", "add {a}, 1", "add {a}, 1", "add {a}, 1",
                    "dec {n}",
                    "jnz 2b",
                    n = inout(reg) ITERATIONS => _,
                    a = inout(reg) 0u64 => _,
                    options(nomem, nostack),
                )
            }
        });
        println!(
            "clock: {:.2} GHz (dependent integer additions)",
            1.0 / cycle_ns
        );
        let cases: [(&str, f64, &dyn Fn()); 12] = [
            (
                "vmulpd",
                10.0,
                &pair!("vmulpd ymm0, ymm14, ymm15", "vmulpd ymm1, ymm14, ymm15"),
            ),
            (
                "vaddpd",
                10.0,
                &pair!("vaddpd ymm0, ymm14, ymm15", "vaddpd ymm1, ymm14, ymm15"),
            ),
            (
                "vfmadd231pd",
                10.0,
                // Each accumulator is zeroed first (a zero idiom, no pipe), so that no FMA
                // waits for the previous one.
                &pair!(
                    "vxorpd ymm0, ymm0, ymm0\n vfmadd231pd ymm0, ymm14, ymm15",
                    "vxorpd ymm1, ymm1, ymm1\n vfmadd231pd ymm1, ymm14, ymm15"
                ),
            ),
            (
                "vblendvpd",
                10.0,
                &pair!(
                    "vblendvpd ymm0, ymm14, ymm15, ymm13",
                    "vblendvpd ymm1, ymm14, ymm15, ymm13"
                ),
            ),
            (
                "vcmpltpd",
                10.0,
                &pair!("vcmpltpd ymm0, ymm14, ymm15", "vcmpltpd ymm1, ymm14, ymm15"),
            ),
            (
                "vandpd",
                10.0,
                &pair!("vandpd ymm0, ymm14, ymm15", "vandpd ymm1, ymm14, ymm15"),
            ),
            (
                "vmulpd + vaddpd",
                10.0,
                &pair!("vmulpd ymm0, ymm14, ymm15", "vaddpd ymm1, ymm14, ymm15"),
            ),
            (
                "vmulpd + vblendvpd",
                10.0,
                &pair!(
                    "vmulpd ymm0, ymm14, ymm15",
                    "vblendvpd ymm1, ymm14, ymm15, ymm13"
                ),
            ),
            (
                "vaddpd + vcmpltpd",
                10.0,
                &pair!("vaddpd ymm0, ymm14, ymm15", "vcmpltpd ymm1, ymm14, ymm15"),
            ),
            (
                "vmulpd + vcmpltpd",
                10.0,
                &pair!("vmulpd ymm0, ymm14, ymm15", "vcmpltpd ymm1, ymm14, ymm15"),
            ),
            (
                "vdivpd",
                4.0,
                &divider!(
                    "vdivpd ymm0, ymm15, ymm14",
                    "vdivpd ymm1, ymm15, ymm14",
                    "vdivpd ymm2, ymm15, ymm14",
                    "vdivpd ymm3, ymm15, ymm14"
                ),
            ),
            (
                "vsqrtpd",
                4.0,
                &divider!(
                    "vsqrtpd ymm0, ymm15",
                    "vsqrtpd ymm1, ymm15",
                    "vsqrtpd ymm2, ymm15",
                    "vsqrtpd ymm3, ymm15"
                ),
            ),
        ];
        for (name, per_iteration, f) in cases {
            let ns = ns_per_instruction(per_iteration, f);
            println!("{name:>20}: {:.2} cycles per instruction", ns / cycle_ns);
        }
    }
}

fn main() {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
        // SAFETY: AVX2 and FMA were just detected on this CPU.
        unsafe { x86::run() };
        return;
    }
    println!("pipes: needs an x86-64 CPU with AVX2 and FMA");
}
