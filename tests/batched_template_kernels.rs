//! The batched template kernels against the scalar ones, design by design: a block's
//! coefficients run in the same lane-generic code as one design's, and the rest of each design
//! in the scalar kernel's own functions, so every result (roots, counts, flags, the conic
//! path and why a design left it, the error of a non-finite input) must agree bit for bit, on
//! every instruction-set path this CPU has, for generic designs, designs that leave the conic
//! fast path (a soft mount), nearly singular linear rows (coincident mounts), singular and
//! sign-flipped inputs and non-finite ones, mixed within blocks and in the scalar tail.

use rollaxis::design::kernel;
use rollaxis::design::template_check::{Degeneracy, Lcg, random_design};
use rollaxis::kernels::{
    self, ConicPath, InstructionSet, KernelError, TemplateBatchResult, TemplateInfo,
};

/// Input rows of `count` designs of `info`: generic, soft-mount and coincident-mount designs,
/// some with every input scaled by a random factor of either sign, some all zero, some with a
/// NaN or infinite input.
fn designs(info: &'static TemplateInfo, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Lcg(seed);
    (0..count)
        .map(|d| {
            let degeneracy = match d % 7 {
                1 => Degeneracy::SoftMount,
                4 => Degeneracy::CoincidentMounts,
                _ => Degeneracy::Generic,
            };
            let design = random_design(info, &mut rng, degeneracy);
            let mut row = kernel::template_inputs_for(&design, info).expect("kernel applies");
            match d % 13 {
                3 => row.iter_mut().for_each(|v| *v *= rng.uniform(-1.5, 1.5)),
                5 => row.iter_mut().for_each(|v| *v = 0.0),
                11 => row[d % info.inputs.len()] = [f64::NAN, f64::INFINITY][d % 2],
                _ => {}
            }
            row
        })
        .collect()
}

fn run_batch(
    info: &TemplateInfo,
    rows: &[Vec<f64>],
    isa: Option<InstructionSet>,
) -> Vec<TemplateBatchResult> {
    let columns: Vec<Vec<f64>> = (0..info.inputs.len())
        .map(|i| rows.iter().map(|r| r[i]).collect())
        .collect();
    let columns: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    let mut out = vec![
        Err(KernelError::InputLength {
            expected: 0,
            got: 0
        });
        rows.len()
    ];
    match isa {
        None => (info.eval_batch)(&columns, &mut out),
        Some(isa) => (info.eval_batch_on)(&columns, &mut out, isa),
    }
    .expect("well-shaped batch");
    out
}

/// Bit for bit: `Debug` prints every f64 to the digits that tell it from its neighbours, and
/// −0 apart from 0 (`==` would not).
fn bits(r: &TemplateBatchResult) -> String {
    format!("{r:?}")
}

#[test]
fn every_batched_template_kernel_gives_the_scalar_kernels_results_bit_for_bit() {
    // Not a multiple of any block width: the last designs take the scalar tail.
    let count = if cfg!(debug_assertions) {
        8 * 7 + 3
    } else {
        8 * 60 + 3
    };
    let paths: Vec<InstructionSet> = InstructionSet::ALL
        .into_iter()
        .filter(|s| s.is_available())
        .collect();
    // Designs that left the conic fast path for the template (the soft mounts do).
    let mut fallbacks = 0;
    for info in kernels::TEMPLATE_KERNELS {
        let rows = designs(info, count, 0x7B47_C4A5 ^ info.solved.len() as u64);
        let scalar: Vec<TemplateBatchResult> = rows.iter().map(|r| (info.eval)(r)).collect();
        let runs = std::iter::once(None).chain(paths.iter().copied().map(Some));
        for isa in runs {
            let batch = run_batch(info, &rows, isa);
            for (d, (b, s)) in batch.iter().zip(&scalar).enumerate() {
                assert_eq!(bits(b), bits(s), "{} {isa:?} design {d}", info.name);
            }
        }
        // The designs reach every branch the batched path must hand to the scalar code.
        let count_of =
            |f: &dyn Fn(&TemplateBatchResult) -> bool| scalar.iter().filter(|r| f(r)).count();
        let non_finite = count_of(&|r| matches!(r, Err(KernelError::NonFiniteInput { .. })));
        let singular = count_of(&|r| matches!(r, Ok(s) if s.singular));
        let rooted = count_of(&|r| matches!(r, Ok(s) if s.n_roots > 0));
        assert!(
            non_finite > 0 && singular > 0 && rooted * 2 > count,
            "{}",
            info.name
        );
        fallbacks +=
            count_of(&|r| matches!(r, Ok(s) if matches!(s.conics, ConicPath::Fallback(_))));
    }
    assert!(fallbacks > 0, "no design left the conic fast path");
}

#[test]
fn a_badly_shaped_batch_or_a_missing_instruction_set_is_an_error() {
    let info = kernels::find_template("cond_i_general_plane_n4").expect("generated");
    let column = vec![1.0; 3];
    let mut out = vec![
        Err(KernelError::InputLength {
            expected: 0,
            got: 0
        });
        3
    ];
    let few: Vec<&[f64]> = vec![&column; info.inputs.len() - 1];
    assert_eq!(
        (info.eval_batch)(&few, &mut out),
        Err(KernelError::InputLength {
            expected: info.inputs.len(),
            got: info.inputs.len() - 1
        })
    );
    let short = vec![1.0; 2];
    let mut columns: Vec<&[f64]> = vec![&column; info.inputs.len()];
    columns[1] = &short;
    assert_eq!(
        (info.eval_batch)(&columns, &mut out),
        Err(KernelError::BatchLength {
            slice: "input column",
            expected: 3,
            got: 2
        })
    );
    for isa in InstructionSet::ALL
        .into_iter()
        .filter(|s| !s.is_available())
    {
        columns[1] = &column;
        assert_eq!(
            (info.eval_batch_on)(&columns, &mut out, isa),
            Err(KernelError::UnavailableInstructionSet(isa))
        );
    }
}
