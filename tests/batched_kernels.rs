//! The batched (structure-of-arrays) kernels against the scalar kernels, design by design, for
//! the exact-condition and the least-squares kernels: the same lane-generic code runs in both,
//! so every root, location and flag must agree bit for bit, on every instruction-set path this
//! CPU has, for designs with real roots, complex roots, singular and nearly singular systems,
//! identical mounts (ties between pivot candidates) and non-finite inputs, mixed within blocks
//! and in the scalar tail.

use rollaxis::design::kernel;
use rollaxis::design::parameters::GammaDesign;
use rollaxis::design::presets;
use rollaxis::design::template_check::Lcg;
use rollaxis::kernels::{
    self, BatchOutput, DesignStatus, InstructionSet, KernelError, KernelInfo, Problem,
};
use rollaxis::model::MountOrientation;

/// Example I with `info`'s mount count, every mount's stiffness, angle and γ drawn at random,
/// or (`identical`) one mount drawn and copied to every position.
fn random_design(info: &KernelInfo, rng: &mut Lcg, identical: bool) -> GammaDesign {
    let mut design = presets::example_i();
    let n = info.n_mounts;
    let mut element = |mut e: rollaxis::model::MountElement| {
        e.stiffness_n_per_m *= rng.uniform(0.5, 2.0);
        e.orientation = MountOrientation::MountingPlane {
            phi_x_rad: rng.uniform(-60.0, 60.0).to_radians(),
        };
        e
    };
    let frame = matches!(info.problem, Problem::Frame | Problem::FramePrinted);
    if frame {
        let template = design.base.frame_mounts[0];
        design.base.frame_mounts = (0..n)
            .map(|_| rollaxis::model::FrameMount {
                element: element(template.element),
                ..template
            })
            .collect();
    } else {
        let template = design.base.powertrain_mounts[0];
        design.base.powertrain_mounts = (0..n)
            .map(|_| rollaxis::model::PowertrainMount {
                element: element(template.element),
                ..template
            })
            .collect();
    }
    let mut gammas: Vec<nalgebra::Vector3<f64>> = (0..n)
        .map(|_| {
            nalgebra::Vector3::new(
                rng.uniform(0.5, 1.5),
                rng.uniform(0.5, 1.5),
                rng.uniform(0.5, 1.5),
            )
        })
        .collect();
    if identical {
        let first = gammas[0];
        gammas.iter_mut().for_each(|g| *g = first);
        let mut elements: Vec<&mut _> = if frame {
            let mounts = design.base.frame_mounts.iter_mut();
            mounts.map(|m| &mut m.element).collect()
        } else {
            let mounts = design.base.powertrain_mounts.iter_mut();
            mounts.map(|m| &mut m.element).collect()
        };
        let first = *elements[0];
        elements.iter_mut().for_each(|e| **e = first);
    }
    if frame {
        design.frame_gamma = gammas;
    } else {
        design.powertrain_gamma = gammas;
    }
    design
}

/// Input rows of many designs: mostly physical designs, some with identical mounts, some with
/// every input scaled by a random factor of either sign (complex pairs and negative roots), some
/// all zero (singular), some without the stiffness of a mount whose location is solved
/// (singular) or with it 10⁻⁴–10⁻¹⁴ of its value (pivots on both sides of the singularity
/// tolerance), some with a NaN or infinite input.
fn designs(info: &'static KernelInfo, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Lcg(seed);
    let solved_mount = info.solved[0]
        .rsplit_once('_')
        .map(|(_, mount)| format!("_{mount}"))
        .expect("locations are named r?_<mount>");
    (0..count)
        .map(|d| {
            let design = random_design(info, &mut rng, d % 11 == 1);
            let mut row = kernel::inputs_for(&design, info).expect("kernel applies");
            let solved_stiffness =
                |name: &str| name.starts_with('k') && name.ends_with(&solved_mount);
            match d % 11 {
                3 | 7 => row.iter_mut().for_each(|v| *v *= rng.uniform(-1.5, 1.5)),
                5 => row.iter_mut().for_each(|v| *v = 0.0),
                2 => {
                    let factor = 10f64.powf(-rng.uniform(4.0, 14.0));
                    for (v, name) in row.iter_mut().zip(info.inputs) {
                        if solved_stiffness(name) {
                            *v *= factor;
                        }
                    }
                }
                9 => {
                    for (v, name) in row.iter_mut().zip(info.inputs) {
                        if solved_stiffness(name) {
                            *v = 0.0;
                        }
                    }
                }
                10 => row[d % info.inputs.len()] = [f64::NAN, f64::INFINITY][d % 2],
                _ => {}
            }
            row
        })
        .collect()
}

struct Batch {
    lambda: Vec<f64>,
    positions: Vec<f64>,
    status: Vec<DesignStatus>,
}

fn run_batch(info: &KernelInfo, rows: &[Vec<f64>], isa: Option<InstructionSet>) -> Batch {
    let n = rows.len();
    let columns: Vec<Vec<f64>> = (0..info.inputs.len())
        .map(|i| rows.iter().map(|r| r[i]).collect())
        .collect();
    let columns: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    let mut batch = Batch {
        lambda: vec![f64::NAN; 2 * n],
        positions: vec![f64::NAN; 2 * info.solved.len() * n],
        status: vec![DesignStatus::default(); n],
    };
    let mut out = BatchOutput {
        lambda_rad2_per_s2: &mut batch.lambda,
        positions_m: &mut batch.positions,
        status: &mut batch.status,
    };
    match isa {
        None => (info.eval_batch)(&columns, &mut out),
        Some(isa) => (info.eval_batch_on)(&columns, &mut out, isa),
    }
    .expect("well-shaped batch");
    batch
}

#[test]
fn batched_kernels_reproduce_the_scalar_kernels_bit_for_bit() {
    // Blocks of 2, 4 or 8 designs: 203 designs leave a tail for the one-design path.
    let count = 203;
    let paths: Vec<InstructionSet> = InstructionSet::ALL
        .into_iter()
        .filter(|isa| isa.is_available())
        .collect();
    assert!(paths.contains(&InstructionSet::Baseline));
    assert!(paths.contains(&InstructionSet::best()));
    for info in kernels::KERNELS {
        let rows = designs(info, count, 0x5eed ^ info.inputs.len() as u64);
        for isa in &paths {
            compare_with_scalar(info, &rows, &run_batch(info, &rows, Some(*isa)));
        }
        compare_with_scalar(info, &rows, &run_batch(info, &rows, None));
    }
}

/// A least-squares kernel's batched blocks take the previous block's first solve when their
/// reduced normal equations (L^T L from the powertrain inertia and r_g1,g2) have its bits, as
/// in a sweep over locations and stiffnesses; that must not change a bit of any design, also
/// where the system changes at a block boundary, inside a block, or back to an earlier one.
#[test]
fn least_squares_blocks_sharing_their_first_solve_reproduce_the_scalar_kernel() {
    let held = |name: &str| name.starts_with("ix") || name.ends_with("_g1g2");
    let paths: Vec<InstructionSet> = InstructionSet::ALL
        .into_iter()
        .filter(|isa| isa.is_available())
        .collect();
    let mut least_squares = 0;
    for info in kernels::KERNELS
        .iter()
        .filter(|k| k.problem == Problem::LeastSquares)
    {
        least_squares += 1;
        assert!(
            info.inputs.iter().filter(|n| held(n)).count() == 6,
            "{}: I_x1, I_xy1, I_xz1 and r_g1,g2 are inputs",
            info.name
        );
        let mut rows = designs(info, 203, 0x5a4e ^ info.inputs.len() as u64);
        // Runs of designs with one system each (the run starts are design indices: 96 and
        // 160 at block boundaries of every width, 101 and 163 inside blocks, 184 back to the
        // system of design 0), every input that is not held as drawn. The designs `designs`
        // scales whole (complex pairs, every 11th + 3 and + 7) and the non-finite inputs keep
        // their own values, so that runs are broken inside and every outcome stays covered.
        let starts = [0, 96, 101, 160, 163];
        let source = |d: usize| match starts.iter().rposition(|s| *s <= d) {
            Some(i) if d < 184 => starts[i],
            _ => 0,
        };
        let systems = rows.clone();
        for (d, row) in rows.iter_mut().enumerate() {
            if d % 11 == 3 || d % 11 == 7 {
                continue;
            }
            for (k, name) in info.inputs.iter().enumerate() {
                if held(name) && row[k].is_finite() {
                    row[k] = systems[source(d)][k];
                }
            }
        }
        for isa in &paths {
            compare_with_scalar(info, &rows, &run_batch(info, &rows, Some(*isa)));
        }
    }
    assert!(
        least_squares > 0,
        "the least-squares kernels are among them"
    );
}

/// Every design of `batch` against the scalar kernel on the same inputs.
fn compare_with_scalar(info: &KernelInfo, rows: &[Vec<f64>], batch: &Batch) {
    let count = rows.len();
    let n_solved = info.solved.len();
    let (mut two_roots, mut complex, mut singular, mut non_finite) = (0, 0, 0, 0);
    for (d, row) in rows.iter().enumerate() {
        let status = batch.status[d];
        let lambda = |r: usize| batch.lambda[r * count + d];
        let position = |r: usize, j: usize| batch.positions[(r * n_solved + j) * count + d];
        let scalar = match (info.eval)(row) {
            Err(KernelError::NonFiniteInput { .. }) => {
                assert!(status.non_finite_input(), "{} design {d}", info.name);
                assert_eq!(status.n_roots(), 0);
                non_finite += 1;
                for r in 0..2 {
                    assert_eq!(lambda(r), 0.0);
                    assert!((0..n_solved).all(|j| position(r, j) == 0.0));
                }
                continue;
            }
            Err(e) => panic!("{}: {e}", info.name),
            Ok(s) => s,
        };
        assert!(!status.non_finite_input());
        assert_eq!(status.n_roots(), scalar.n_roots, "{} design {d}", info.name);
        assert_eq!(
            status.complex_roots(),
            scalar.complex_roots,
            "{} {d}",
            info.name
        );
        assert_eq!(
            status.singular(),
            scalar.singular,
            "{} design {d}",
            info.name
        );
        for r in 0..2 {
            // Roots beyond n_roots are zero in both.
            assert_eq!(
                lambda(r).to_bits(),
                scalar.lambda_rad2_per_s2[r].to_bits(),
                "{} design {d} root {r}: λ {} vs {}",
                info.name,
                lambda(r),
                scalar.lambda_rad2_per_s2[r]
            );
            for j in 0..n_solved {
                assert_eq!(
                    position(r, j).to_bits(),
                    scalar.positions_m[r][j].to_bits(),
                    "{} design {d} root {r} location {j}",
                    info.name
                );
            }
        }
        two_roots += usize::from(scalar.n_roots == 2);
        complex += usize::from(scalar.complex_roots);
        singular += usize::from(scalar.singular);
    }
    // The comparison covered every kind of outcome.
    assert!(
        two_roots > 0 && complex > 0 && singular > 0 && non_finite > 0,
        "{}: {two_roots} two-root, {complex} complex, {singular} singular, {non_finite} non-finite",
        info.name
    );
}

#[test]
fn typed_batch_input_is_the_flat_columns() {
    let info = kernels::find("cond_i_example_ii_n4").expect("Example II kernel");
    let rows = designs(info, 17, 11);
    let column = |i: usize| -> Vec<f64> { rows.iter().map(|r| r[i]).collect() };
    let columns: Vec<Vec<f64>> = (0..info.inputs.len()).map(column).collect();
    let by_name = |name: &str| -> &[f64] {
        let i = info.inputs.iter().position(|n| *n == name).expect("input");
        &columns[i]
    };
    let typed = kernels::CondIExampleIiN4Batch {
        kyy_m1_n_per_m: by_name("kyy_m1"),
        kzz_m1_n_per_m: by_name("kzz_m1"),
        kyz_m1_n_per_m: by_name("kyz_m1"),
        kyy_m2_n_per_m: by_name("kyy_m2"),
        kzz_m2_n_per_m: by_name("kzz_m2"),
        kyz_m2_n_per_m: by_name("kyz_m2"),
        kyy_m3_n_per_m: by_name("kyy_m3"),
        kzz_m3_n_per_m: by_name("kzz_m3"),
        kyz_m3_n_per_m: by_name("kyz_m3"),
        kyy_m4_n_per_m: by_name("kyy_m4"),
        kzz_m4_n_per_m: by_name("kzz_m4"),
        kyz_m4_n_per_m: by_name("kyz_m4"),
        rx_m1_m: by_name("rx_m1"),
        ry_m1_m: by_name("ry_m1"),
        rz_m1_m: by_name("rz_m1"),
        rx_m2_m: by_name("rx_m2"),
        rx_m3_m: by_name("rx_m3"),
        ry_m3_m: by_name("ry_m3"),
        rz_m3_m: by_name("rz_m3"),
        rx_m4_m: by_name("rx_m4"),
        ix_g1_kg_m2: by_name("ix_g1"),
        ixy_g1_kg_m2: by_name("ixy_g1"),
        ixz_g1_kg_m2: by_name("ixz_g1"),
    };
    let n = rows.len();
    let mut lambda = vec![0.0; 2 * n];
    let mut positions = vec![0.0; 8 * n];
    let mut status = vec![DesignStatus::default(); n];
    kernels::cond_i_example_ii_n4_batch(
        &typed,
        &mut BatchOutput {
            lambda_rad2_per_s2: &mut lambda,
            positions_m: &mut positions,
            status: &mut status,
        },
    )
    .expect("well-shaped batch");
    let flat = run_batch(info, &rows, None);
    assert_eq!(lambda, flat.lambda);
    assert_eq!(positions, flat.positions);
    assert_eq!(status, flat.status);
}

#[test]
fn misshapen_batches_are_errors_that_name_the_slice() {
    let info = kernels::find("cond_i_example_ii_n4").expect("Example II kernel");
    let eval_batch = info.eval_batch;
    let n = 10;
    let column = vec![1.0; n];
    let short = vec![1.0; n - 1];
    let mut lambda = vec![0.0; 2 * n];
    let mut positions = vec![0.0; 8 * n];
    let mut status = vec![DesignStatus::default(); n];
    let mut run = |columns: &[&[f64]], lambda_len: usize, positions_len: usize| {
        eval_batch(
            columns,
            &mut BatchOutput {
                lambda_rad2_per_s2: &mut lambda[..lambda_len],
                positions_m: &mut positions[..positions_len],
                status: &mut status,
            },
        )
    };
    let np = info.inputs.len();
    let full: Vec<&[f64]> = vec![&column; np];
    assert_eq!(
        run(&full[..np - 1], 2 * n, 8 * n),
        Err(KernelError::InputLength {
            expected: np,
            got: np - 1
        })
    );
    let mut ragged = full.clone();
    ragged[4] = &short;
    assert_eq!(
        run(&ragged, 2 * n, 8 * n),
        Err(KernelError::BatchLength {
            slice: "input column",
            expected: n,
            got: n - 1
        })
    );
    assert!(matches!(
        run(&full, 2 * n - 1, 8 * n),
        Err(KernelError::BatchLength {
            slice: "lambda_rad2_per_s2",
            ..
        })
    ));
    assert!(matches!(
        run(&full, 2 * n, 8 * n - 2),
        Err(KernelError::BatchLength {
            slice: "positions_m",
            ..
        })
    ));
    assert_eq!(run(&full, 2 * n, 8 * n), Ok(()));
}
