//! The kernel evaluator and the numeric evaluator solve the same designs independently: their
//! roots agree, and every root satisfies condition (i) on the assembled model.

use rollaxis::assembly::assemble;
use rollaxis::design::conditions::{condition_i, condition_i_scale};
use rollaxis::design::kernel::{find, find_for as matching};
use rollaxis::design::presets::example_ii;
use rollaxis::kernels::{KernelError, KernelInfo};
use rollaxis::sweep::evaluator::{DesignEvaluator, Root, Status};
use rollaxis::sweep::kernel_evaluator::KernelEvaluator;
use rollaxis::sweep::numeric_evaluator::NumericEvaluator;
use rollaxis::sweep::parameter::SweepParameter;
use rollaxis::sweep::setup;
use rollaxis::sweep::space::{DesignSpace, Sampling, SweepAxis};

fn names(names: &[&str]) -> Vec<SweepParameter> {
    names.iter().map(|n| n.parse().expect("name")).collect()
}

fn swept() -> Vec<SweepParameter> {
    names(&["gy_m3", "gz_m3", "gx_m1"])
}

fn space() -> DesignSpace {
    let axes: Vec<SweepAxis> = ["gy_m3=0.5:1.0", "gz_m3=0.6:1.2", "gx_m1=0.8:1.2"]
        .iter()
        .map(|s| s.parse().expect("axis"))
        .collect();
    DesignSpace::new(axes, Sampling::Random { count: 12, seed: 5 }).expect("space")
}

#[test]
fn example_ii_selection_has_a_kernel() {
    let preset = example_ii();
    let kernel = matching(&preset.selection, 4).expect("a kernel for Example II");
    assert_eq!(find(kernel.name).map(|k| k.name), Ok(kernel.name));
}

#[test]
fn kernel_roots_equal_numeric_roots_and_satisfy_condition_i() {
    let plan = setup::preset(2).expect("Example II");
    let kernel = plan.kernel.expect("kernel");
    let variation = plan.variation(swept()).expect("variation");
    let k = KernelEvaluator::new(kernel, &variation).expect("kernel evaluator");
    let n = NumericEvaluator::new(&variation, plan.selection.clone()).expect("numeric evaluator");
    let preset = example_ii();
    assert_eq!(k.solved(), n.solved());
    let space = space();
    let mut values = vec![0.0; 3];
    let (mut from_kernel, mut from_numeric) = (Vec::<Root>::new(), Vec::<Root>::new());
    let mut compared = 0;
    for i in 0..space.len() {
        space.values(i, &mut values);
        let ks = k.evaluate(&values, &mut from_kernel);
        let ns = n.evaluate(&values, &mut from_numeric);
        assert_eq!(ks, Status::Roots, "design {i}: {values:?}");
        for root in &from_kernel {
            let mut design = preset.design.clone();
            for (p, v) in swept().iter().zip(&values) {
                design.set(p.gamma().expect("a γ"), *v);
            }
            for (p, v) in k.solved().iter().zip(&root.solved) {
                design.set(*p, *v);
            }
            let a = assemble(&design.system());
            let lambda = root.lambda_rad2_per_s2;
            let residual = condition_i(&a, lambda).amax() / condition_i_scale(&a, lambda);
            assert!(residual < 1e-9, "design {i}: residual {residual:e}");
        }
        // The numeric solver finds the roots its starting points lead to: each of them is one of
        // the kernel's.
        if ns == Status::Roots {
            for r in &from_numeric {
                let twin = from_kernel
                    .iter()
                    .find(|q| {
                        (q.lambda_rad2_per_s2 - r.lambda_rad2_per_s2).abs()
                            <= 1e-7 * r.lambda_rad2_per_s2
                    })
                    .unwrap_or_else(|| {
                        panic!("design {i}: numeric root {r:?} not in {from_kernel:?}")
                    });
                for j in 0..k.solved().len() {
                    let (a, b) = (twin.solved[j], r.solved[j]);
                    assert!(
                        (a - b).abs() <= 1e-6 * (1.0 + b.abs()),
                        "design {i}: γ {a} vs {b}"
                    );
                }
                compared += 1;
            }
        }
    }
    assert!(compared > 0, "the numeric solver confirmed no root");
}

#[test]
fn least_squares_kernel_matches_the_numeric_minimum_norm_solution() {
    let plan = rollaxis::sweep::setup::preset(3).expect("Example III");
    let kernel = plan.kernel.expect("a kernel for Example III");
    let variation = plan
        .variation(names(&["gx_m2", "gz_m1"]))
        .expect("variation");
    let k = KernelEvaluator::new(kernel, &variation).expect("kernel evaluator");
    let n = NumericEvaluator::new(&variation, plan.selection.clone()).expect("numeric evaluator");
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for values in [[0.9, 1.4], [0.85, 1.3], [1.0, 1.5]] {
        assert_eq!(k.evaluate(&values, &mut a), Status::Roots);
        assert_eq!(n.evaluate(&values, &mut b), Status::Roots);
        assert_eq!(a.len(), b.len(), "{values:?}: {a:?} vs {b:?}");
        for (x, y) in a.iter().zip(&b) {
            let (lx, ly) = (x.lambda_rad2_per_s2, y.lambda_rad2_per_s2);
            assert!((lx - ly).abs() <= 1e-7 * ly, "{values:?}: λ {lx} vs {ly}");
            for j in 0..k.solved().len() {
                let (g, h) = (x.solved[j], y.solved[j]);
                assert!(
                    (g - h).abs() <= 1e-6 * (1.0 + h.abs()),
                    "{values:?}: γ {g} vs {h}"
                );
            }
        }
    }
}

/// Every kernel root of every design zeroes condition (i) on the assembled varied design, and
/// the numeric solver's roots are among the kernel's.
fn assert_kernel_solves_the_varied_designs(axes: &[&str], expect_direct: bool) {
    let plan = setup::preset(2).expect("Example II");
    let kernel = plan.kernel.expect("kernel");
    let parsed: Vec<SweepAxis> = axes.iter().map(|s| s.parse().expect("axis")).collect();
    let swept = parsed.iter().map(|a| a.parameter).collect();
    let space =
        DesignSpace::new(parsed, Sampling::LatinHypercube { count: 10, seed: 3 }).expect("space");
    let variation = plan.variation(swept).expect("variation");
    let k = KernelEvaluator::new(kernel, &variation).expect("kernel evaluator");
    assert_eq!(k.is_direct(), expect_direct, "{axes:?}");
    let n = NumericEvaluator::new(&variation, plan.selection.clone()).expect("numeric evaluator");
    let mut values = vec![0.0; axes.len()];
    let (mut from_kernel, mut from_numeric) = (Vec::<Root>::new(), Vec::<Root>::new());
    let mut confirmed = 0;
    for i in 0..space.len() {
        space.values(i, &mut values);
        assert_eq!(
            k.evaluate(&values, &mut from_kernel),
            Status::Roots,
            "{values:?}"
        );
        let varied = variation.design(&values).expect("a physical design");
        for root in &from_kernel {
            let mut design = varied.clone();
            for (p, v) in k.solved().iter().zip(&root.solved) {
                design.set(*p, *v);
            }
            let a = assemble(&design.system());
            let lambda = root.lambda_rad2_per_s2;
            let residual = condition_i(&a, lambda).amax() / condition_i_scale(&a, lambda);
            assert!(
                residual < 1e-9,
                "{axes:?} {values:?}: residual {residual:e}"
            );
        }
        if n.evaluate(&values, &mut from_numeric) == Status::Roots {
            for r in &from_numeric {
                assert!(
                    from_kernel
                        .iter()
                        .any(|q| (q.lambda_rad2_per_s2 - r.lambda_rad2_per_s2).abs()
                            <= 1e-7 * r.lambda_rad2_per_s2),
                    "{axes:?} {values:?}: numeric root {r:?} not in {from_kernel:?}"
                );
                confirmed += 1;
            }
        }
    }
    assert!(
        confirmed > 0,
        "{axes:?}: the numeric solver confirmed no root"
    );
}

#[test]
fn stiffness_and_angle_sweeps_solve_the_varied_design() {
    assert_kernel_solves_the_varied_designs(
        &[
            "kz_m2_n_per_m=6e5:1.1e6",
            "ky_m1_n_per_m=2e5:5e5",
            "kx_m4_n_per_m=2e5:5e5",
            "phix_m3_deg=10:50",
            "gy_m3=0.6:0.8",
        ],
        true,
    );
}

#[test]
fn inertia_sweeps_solve_the_rebuilt_design() {
    assert_kernel_solves_the_varied_designs(
        &[
            "ixy1_kg_m2=0.05:0.2",
            "ix1_kg_m2=1.8:2.1",
            "iyz1_kg_m2=-0.12:0.0",
            "kz_m2_n_per_m=6e5:1.1e6",
            "gz_m3=0.8:1.0",
        ],
        false,
    );
}

/// The direct path (inputs written in place) and the full path (the design rebuilt and every
/// input looked up) are independent routes to the same kernel inputs.
#[test]
fn direct_and_full_paths_give_the_same_roots() {
    let plan = setup::preset(2).expect("Example II");
    let kernel = plan.kernel.expect("kernel");
    let common = ["kz_m2_n_per_m", "phix_m2_deg", "gy_m3"];
    let evaluator = |extra: Option<&str>| {
        let mut swept = names(&common);
        swept.extend(extra.map(|e| e.parse::<SweepParameter>().expect("name")));
        let variation = plan.variation(swept).expect("variation");
        KernelEvaluator::new(kernel, &variation).expect("kernel evaluator")
    };
    let direct = evaluator(None);
    // The frame's own I_x' and the powertrain's I_x' at their base values: the frame one keeps
    // Γ_TRA, the powertrain one rebuilds the design from the source system.
    let frame_ix = plan.design.base.frame.inertia_kg_m2[(0, 0)];
    let powertrain_ix = plan.design.base.powertrain.inertia_kg_m2[(0, 0)];
    let full = [
        (evaluator(Some("ix2_kg_m2")), frame_ix, 1e-13),
        (evaluator(Some("ix1_kg_m2")), powertrain_ix, 1e-9),
    ];
    assert!(direct.is_direct());
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for values in [[7e5, -30.0, 0.7], [9.5e5, -20.0, 0.6], [6e5, -45.0, 0.85]] {
        assert_eq!(direct.evaluate(&values, &mut a), Status::Roots);
        for (other, ix, tolerance) in &full {
            assert!(!other.is_direct());
            let with_ix = [values[0], values[1], values[2], *ix];
            assert_eq!(other.evaluate(&with_ix, &mut b), Status::Roots);
            assert_eq!(a.len(), b.len(), "{values:?}");
            for (x, y) in a.iter().zip(&b) {
                let (lx, ly) = (x.lambda_rad2_per_s2, y.lambda_rad2_per_s2);
                assert!(
                    (lx - ly).abs() <= tolerance * ly,
                    "{values:?}: λ {lx} vs {ly}"
                );
                for j in 0..direct.solved().len() {
                    let (g, h) = (x.solved[j], y.solved[j]);
                    assert!(
                        (g - h).abs() <= tolerance * (1.0 + h.abs()),
                        "{values:?}: γ {g} vs {h}"
                    );
                }
            }
        }
    }
}

/// The frame kernel's known column K_g2,m q_TRA (Eq. 11) moves with the powertrain mounts, so a
/// swept powertrain location or stiffness reaches the frame design.
#[test]
fn frame_kernel_follows_swept_powertrain_mounts() {
    let plan = setup::preset(4).expect("Example IV");
    let kernel = plan.kernel.expect("a kernel for Example IV");
    let variation = plan
        .variation(names(&["gz_m3", "kz_m1_n_per_m"]))
        .expect("variation");
    let k = KernelEvaluator::new(kernel, &variation).expect("kernel evaluator");
    assert!(!k.is_direct());
    let n = NumericEvaluator::new(&variation, plan.selection.clone()).expect("numeric evaluator");
    let (mut a, mut b) = (Vec::new(), Vec::new());
    let mut lambdas = Vec::new();
    for values in [[0.9, 840e3], [0.75, 840e3], [0.9, 1.2e6]] {
        assert_eq!(k.evaluate(&values, &mut a), Status::Roots, "{values:?}");
        assert_eq!(n.evaluate(&values, &mut b), Status::Roots, "{values:?}");
        for r in &b {
            assert!(
                a.iter()
                    .any(|q| (q.lambda_rad2_per_s2 - r.lambda_rad2_per_s2).abs()
                        <= 1e-7 * r.lambda_rad2_per_s2),
                "{values:?}: numeric root {r:?} not in {a:?}"
            );
        }
        lambdas.push(a[0].lambda_rad2_per_s2);
    }
    assert!(
        lambdas[1] != lambdas[0] && lambdas[2] != lambdas[0],
        "the powertrain mounts did not reach the frame design: {lambdas:?}"
    );
}

#[test]
fn an_unphysical_inertia_is_a_status_not_a_crash() {
    let plan = setup::preset(2).expect("Example II");
    let kernel = plan.kernel.expect("kernel");
    let variation = plan
        .variation(names(&["ixy1_kg_m2", "ix1_kg_m2"]))
        .expect("variation");
    let k = KernelEvaluator::new(kernel, &variation).expect("kernel evaluator");
    let n = NumericEvaluator::new(&variation, plan.selection.clone()).expect("numeric evaluator");
    let mut roots = Vec::new();
    // I_x'y' larger than √(I_x' I_y'): not positive definite. I_x' above I_y' + I_z': positive
    // definite, but no rigid body has these moments (Eq. 19).
    for values in [[3.0, 1.94], [0.129, 7.0]] {
        assert_eq!(
            k.evaluate(&values, &mut roots),
            Status::UnphysicalInertia,
            "{values:?}"
        );
        assert!(roots.is_empty());
        assert_eq!(
            n.evaluate(&values, &mut roots),
            Status::UnphysicalInertia,
            "{values:?}"
        );
    }
}

/// A sweep on the direct path solves blocks of designs with the batched kernel; every design gets
/// the status and the roots, bit for bit, of the scalar kernel evaluated on its own.
#[test]
fn batched_sweep_designs_equal_scalar_evaluations() {
    let plan = setup::preset(2).expect("Example II");
    let kernel = plan.kernel.expect("kernel");
    // 961 designs: seven full blocks and a partial one; the wide longitudinal ranges reach
    // singular systems and complex roots as well as real ones.
    let axes: Vec<SweepAxis> = [
        "gx_m1=-3:3:31",
        "gx_m4=-3:3:31",
        "kz_m2_n_per_m=9e5:9e5:1",
        "phix_m4_deg=-60:60:1",
    ]
    .iter()
    .map(|s| s.parse().expect("axis"))
    .collect();
    let swept = axes.iter().map(|a| a.parameter).collect();
    let space = DesignSpace::new(axes, Sampling::Grid).expect("space");
    let variation = plan.variation(swept).expect("variation");
    let k = KernelEvaluator::new(kernel, &variation).expect("kernel evaluator");
    assert!(k.is_direct());
    let mut seen = Vec::new();
    let mut values = vec![0.0; 4];
    let mut scalar = Vec::new();
    k.evaluate_designs(
        &space,
        0..space.len(),
        &mut |index, swept, status, roots| {
            space.values(index, &mut values);
            assert_eq!(swept, &values[..], "design {index}");
            let expected = k.evaluate(swept, &mut scalar);
            assert_eq!(status, expected, "design {index}: {swept:?}");
            assert_eq!(roots.len(), scalar.len(), "design {index}");
            for (a, b) in roots.iter().zip(&scalar) {
                assert_eq!(
                    a.lambda_rad2_per_s2.to_bits(),
                    b.lambda_rad2_per_s2.to_bits(),
                    "design {index}: λ"
                );
                for (x, y) in a.solved.iter().zip(&b.solved) {
                    assert_eq!(x.to_bits(), y.to_bits(), "design {index}: γ");
                }
            }
            seen.push((index, status));
        },
    );
    let indices: Vec<u64> = seen.iter().map(|(i, _)| *i).collect();
    assert_eq!(indices, (0..space.len()).collect::<Vec<_>>());
    for status in [Status::Roots, Status::ComplexRoots, Status::Singular] {
        assert!(
            seen.iter().any(|(_, s)| *s == status),
            "the ranges should reach {status:?} designs"
        );
    }
}

/// The kernel evaluator without its block path, so a sweep records its designs one at a time
/// (`RowMaker::record`) instead of a block at a time (`RowMaker::record_block`).
struct DesignByDesign<'a>(&'a KernelEvaluator);

impl DesignEvaluator for DesignByDesign<'_> {
    fn name(&self) -> &str {
        self.0.name()
    }

    fn swept(&self) -> &[SweepParameter] {
        self.0.swept()
    }

    fn solved(&self) -> &[rollaxis::design::parameters::Unknown] {
        self.0.solved()
    }

    fn evaluate(&self, swept_values: &[f64], out: &mut Vec<Root>) -> Status {
        self.0.evaluate(swept_values, out)
    }

    fn evaluate_designs(
        &self,
        space: &DesignSpace,
        designs: std::ops::Range<u64>,
        record: &mut rollaxis::sweep::evaluator::Record<'_>,
    ) {
        self.0.evaluate_designs(space, designs, record);
    }
}

/// The rows of `space` recorded a block at a time (feasible γ in [-1, 1]) equal those recorded
/// design by design, all of them and the `top_k` best by Ω_TRA; returns the block-recorded rows.
fn block_rows_against_design_by_design(
    plan: &setup::Plan,
    k: &KernelEvaluator,
    variation: &rollaxis::sweep::variation::Variation,
    swept: &[SweepParameter],
    space: &DesignSpace,
    top_k: usize,
) -> Vec<arrow_array::RecordBatch> {
    use rollaxis::sweep::design_rows::RowMaker;
    use rollaxis::sweep::feasibility::{Bounds, Feasibility};
    use rollaxis::sweep::run::Sweep;
    use rollaxis::sweep::top::RankBy;

    let feasibility = Feasibility::new(
        &plan.design,
        swept,
        k.solved(),
        Bounds::gamma(Some((-1.0, 1.0))),
    )
    .expect("feasibility");
    let rows = RowMaker::new(feasibility, k.solved(), variation, false);
    assert!(rows.takes_blocks());
    let one_by_one = DesignByDesign(k);
    let sweep = |evaluator: &dyn DesignEvaluator, top| {
        Sweep {
            evaluator,
            rows: &rows,
            space,
            range: 0..space.len(),
        }
        .table(top, Vec::new())
        .expect("table")
    };
    let blocks = sweep(k, None);
    assert_eq!(blocks, sweep(&one_by_one, None), "every row");
    let top = Some((top_k, RankBy::Omega));
    assert_eq!(sweep(k, top), sweep(&one_by_one, top), "the --top rows");
    blocks
}

/// Rows and `--top` list recorded a block at a time (feasibility on the block's columns, rows
/// built column by column, top-k keys checked first) equal those recorded design by design, on
/// designs that reach every kind of row: rootless, out of bounds, inside the body, feasible.
#[test]
fn block_rows_equal_design_by_design_rows() {
    use arrow_array::{Array, BooleanArray};

    let plan = setup::preset(2).expect("Example II");
    let kernel = plan.kernel.expect("kernel");
    let axes: Vec<SweepAxis> = [
        "gy_m1=0.3:1.5",
        "gz_m1=0.3:1.5",
        "gy_m3=0.2:1.2",
        "gx_m4=-3:3",
    ]
    .iter()
    .map(|s| s.parse().expect("axis"))
    .collect();
    let swept: Vec<SweepParameter> = axes.iter().map(|a| a.parameter).collect();
    let space = DesignSpace::new(
        axes,
        Sampling::LatinHypercube {
            count: 9000,
            seed: 3,
        },
    )
    .expect("space");
    let variation = plan.variation(swept.clone()).expect("variation");
    let k = KernelEvaluator::new(kernel, &variation).expect("kernel evaluator");
    assert!(k.is_direct());
    let blocks = block_rows_against_design_by_design(&plan, &k, &variation, &swept, &space, 40);
    let flags = |name: &str| {
        let mut counts = [0usize; 3];
        for batch in &blocks {
            let column = batch.column_by_name(name).expect("column");
            let column = column
                .as_any()
                .downcast_ref::<BooleanArray>()
                .expect("booleans");
            for i in 0..column.len() {
                counts[if column.is_null(i) {
                    2
                } else {
                    usize::from(column.value(i))
                }] += 1;
            }
        }
        counts
    };
    for name in ["in_bounds", "outside_body", "feasible"] {
        let [no, yes, rootless] = flags(name);
        assert!(
            no > 0 && yes > 0 && rootless > 0,
            "{name}: {no} {yes} {rootless}"
        );
    }
}

/// The full path (each design built from its values, every input looked up) solves blocks of
/// designs through the batched kernel too: every design's status and roots, bit for bit, are
/// the scalar kernel's on that design alone. Swept inertias (Example II, reaching unphysical
/// inertias, which have no inputs) and the frame kernel following swept powertrain mounts
/// (Example IV).
/// Every design of `space` evaluated in blocks and one at a time: the same status, λ and solved
/// values bit for bit. Returns the statuses in design order and whether the evaluator ran blocks.
fn blocks_against_scalar(
    k: &KernelEvaluator,
    space: &DesignSpace,
    label: &str,
) -> (Vec<Status>, bool) {
    let mut statuses = Vec::new();
    let (mut values, mut from_block, mut scalar) = (Vec::new(), Vec::new(), Vec::new());
    let blocks = k.evaluate_blocks(space, 0..space.len(), &mut |block| {
        values.resize(k.swept().len(), 0.0);
        for d in 0..block.len {
            let index = block.first + d as u64;
            let status = block.design(d, &mut values, &mut from_block);
            let expected = k.evaluate(&values, &mut scalar);
            assert_eq!(status, expected, "{label}, design {index}: {values:?}");
            assert_eq!(from_block.len(), scalar.len(), "{label}, design {index}");
            for (a, b) in from_block.iter().zip(&scalar) {
                assert_eq!(
                    a.lambda_rad2_per_s2.to_bits(),
                    b.lambda_rad2_per_s2.to_bits(),
                    "{label}, design {index}: λ"
                );
                for (x, y) in a.solved.iter().zip(&b.solved) {
                    assert_eq!(x.to_bits(), y.to_bits(), "{label}, design {index}: γ");
                }
            }
            statuses.push(status);
        }
    });
    assert_eq!(statuses.len() as u64, space.len(), "{label}");
    (statuses, blocks)
}

#[test]
fn full_path_blocks_equal_scalar_evaluations() {
    let cases: [(u8, &[&str], Status); 2] = [
        (
            2,
            &[
                "ixy1_kg_m2=-0.6:0.6:13",
                "ix1_kg_m2=1.0:7.0:9",
                "gz_m3=0.6:1.2:3",
            ],
            Status::UnphysicalInertia,
        ),
        (
            4,
            &["gz_m3=0.5:1.2:20", "kz_m1_n_per_m=4e5:1.5e6:19"],
            Status::Roots,
        ),
    ];
    for (preset, axes, reached) in cases {
        let plan = setup::preset(preset).expect("preset");
        let kernel = plan.kernel.expect("kernel");
        let axes: Vec<SweepAxis> = axes.iter().map(|s| s.parse().expect("axis")).collect();
        let swept = axes.iter().map(|a| a.parameter).collect();
        let space = DesignSpace::new(axes, Sampling::Grid).expect("space");
        let variation = plan.variation(swept).expect("variation");
        let k = KernelEvaluator::new(kernel, &variation).expect("kernel evaluator");
        assert!(!k.is_direct(), "preset {preset}");
        let (statuses, blocks) = blocks_against_scalar(&k, &space, &format!("preset {preset}"));
        assert!(blocks, "preset {preset}: the full path runs in blocks");
        for status in [Status::Roots, reached] {
            assert!(
                statuses.contains(&status),
                "preset {preset}: the ranges should reach {status:?} designs"
            );
        }
    }
}

/// Example III's least-squares kernel solves its blocks with its batched variant, and where a
/// batched call fails (the same kernel with batched entry points that always refuse) with the
/// scalar kernel on each lane of the block's columns: either way every design's status and roots, bit
/// for bit, are those of the scalar kernel on that design alone, on the direct path (fixed γ and
/// a stiffness, wide enough to reach designs with complex roots) and on the full path (swept
/// inertias, reaching unphysical ones). The direct path's rows and `--top` list recorded a
/// block at a time equal those recorded design by design.
#[test]
fn least_squares_blocks_equal_scalar_evaluations() {
    let plan = setup::preset(3).expect("Example III");
    let batched = plan.kernel.expect("kernel");
    fn refused(columns: &[&[f64]]) -> KernelError {
        KernelError::BatchLength {
            slice: "columns",
            expected: 0,
            got: columns.len(),
        }
    }
    let scalar_only: &'static KernelInfo = Box::leak(Box::new(KernelInfo {
        eval_batch: |columns, _| Err(refused(columns)),
        eval_batch_on: |columns, _, _| Err(refused(columns)),
        ..*batched
    }));
    let cases: [(&[&str], bool, Status); 2] = [
        (
            &[
                "gx_m1=-3:3:23",
                "gz_m1=-2:3:11",
                "kz_m3_n_per_m=4e5:1.5e6:3",
            ],
            true,
            Status::ComplexRoots,
        ),
        (
            &[
                "ixy1_kg_m2=-0.6:0.6:13",
                "ix1_kg_m2=1.0:7.0:9",
                "gz_m1=0.6:1.2:3",
            ],
            false,
            Status::UnphysicalInertia,
        ),
    ];
    for (kernel, (axes, direct, reached)) in [batched, scalar_only]
        .into_iter()
        .flat_map(|kernel| cases.map(|case| (kernel, case)))
    {
        let axes: Vec<SweepAxis> = axes.iter().map(|s| s.parse().expect("axis")).collect();
        let swept: Vec<SweepParameter> = axes.iter().map(|a| a.parameter).collect();
        let space = DesignSpace::new(axes, Sampling::Grid).expect("space");
        let variation = plan.variation(swept.clone()).expect("variation");
        let k = KernelEvaluator::new(kernel, &variation).expect("kernel evaluator");
        assert_eq!(k.is_direct(), direct);
        let label = format!("{swept:?}, batched {}", std::ptr::eq(kernel, batched));
        let (statuses, blocks) = blocks_against_scalar(&k, &space, &label);
        assert!(blocks, "{label}: the kernel runs in blocks");
        for status in [Status::Roots, reached] {
            assert!(
                statuses.contains(&status),
                "{label}: the ranges should reach {status:?} designs"
            );
        }
        if !direct {
            continue;
        }
        block_rows_against_design_by_design(&plan, &k, &variation, &swept, &space, 25);
    }
}
