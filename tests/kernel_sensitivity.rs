//! The generated linearisations of the kernels' own equations (`EQUATION_JACOBIANS`) against
//! the kernels themselves: at every real root of random inputs, −[∂F/∂u ∂F/∂λ]⁻¹ ∂F/∂p from
//! the generated derivatives must equal the central difference of the kernel's root in each
//! input (re-running the kernel, Richardson-extrapolated), for every closed-form, frame,
//! least-squares and template kernel. Then the kernel path of `solve --sensitivity`
//! (`kernel_sensitivity`) against the model path (`sensitivity`) on the same roots: the two
//! share no code but `LinearisedRoot`.
//!
//! "Well conditioned": the condition number `LinearisedRoot::equilibrated` reports for the
//! scaled [∂F/∂u ∂F/∂λ] is at most [`WELL_CONDITIONED`]. The difference loses about cond · ε / h of
//! its digits, so roots above it are counted, reported and skipped, never silently.

use nalgebra::{DMatrix, DVector};
use rollaxis::design::kernel::{self, condition_of};
use rollaxis::design::kernel_sensitivity::{self, KernelEquations};
use rollaxis::design::numeric::{Selection, Solution};
use rollaxis::design::parameters::GammaDesign;
use rollaxis::design::perturb;
use rollaxis::design::presets;
use rollaxis::design::sensitivity::{self, LinearisedRoot};
use rollaxis::kernels::input::InertiaEntry;
use rollaxis::kernels::{self, KernelInput, Problem};
use rollaxis::sweep::parameter::SweepParameter;
use rollaxis::sweep::random;

/// Roots whose scaled Jacobian has a larger condition number are counted and skipped.
const WELL_CONDITIONED: f64 = 1e4;

/// Relative agreement required, against the root's largest scaled derivative.
const AGREEMENT: f64 = 1e-6;

/// Random inputs per kernel.
const DESIGNS: u64 = 40;

/// A typical magnitude of an input of this kind (the scale of its random values and of its
/// difference step).
fn typical(input: KernelInput) -> f64 {
    match input {
        KernelInput::Stiffness { .. } | KernelInput::PrincipalStiffness { .. } => 5e5,
        KernelInput::Position { .. }
        | KernelInput::Offset { .. }
        | KernelInput::MetresPerGamma { .. } => 0.3,
        KernelInput::Inertia { .. } | KernelInput::InertialInertia { .. } => 2.0,
        KernelInput::KnownColumn { .. } => 1e5,
        KernelInput::PrincipalDirection { .. } => 0.5,
    }
}

/// One random value of input `input`: diagonal stiffness and inertia entries positive and
/// dominant, the rest of either sign.
fn random_input(input: KernelInput, u: f64) -> f64 {
    let t = typical(input);
    let positive = match input {
        KernelInput::Stiffness { row, col, .. } => row == col,
        KernelInput::PrincipalStiffness { .. } => true,
        KernelInput::Inertia { entry, .. } => {
            matches!(
                entry,
                InertiaEntry::Ix | InertiaEntry::Iy | InertiaEntry::Iz
            )
        }
        KernelInput::PrincipalDirection { row, col, .. } => row == col,
        _ => false,
    };
    if positive {
        t * (0.5 + u)
    } else {
        let small = matches!(
            input,
            KernelInput::Stiffness { .. } | KernelInput::Inertia { .. }
        );
        t * (2.0 * u - 1.0) * if small { 0.2 } else { 1.0 }
    }
}

type Roots = Vec<(f64, Vec<f64>)>;

/// A kernel's real roots for a flat input vector.
type Eval = Box<dyn Fn(&[f64]) -> Roots>;

/// A kernel under test: its names and an evaluation returning its real roots.
struct Kernel {
    name: &'static str,
    problem: Problem,
    inputs: &'static [&'static str],
    input_kinds: &'static [KernelInput],
    eval: Eval,
}

fn closed_form(info: &'static kernels::KernelInfo) -> Kernel {
    Kernel {
        name: info.name,
        problem: info.problem,
        inputs: info.inputs,
        input_kinds: info.input_kinds,
        eval: Box::new(move |p| match (info.eval)(p) {
            Ok(s) if !s.singular => s.roots().map(|(l, u)| (l, u.to_vec())).collect(),
            _ => Vec::new(),
        }),
    }
}

fn template(info: &'static kernels::TemplateInfo) -> Kernel {
    Kernel {
        name: info.name,
        problem: info.problem,
        inputs: info.inputs,
        input_kinds: info.input_kinds,
        eval: Box::new(move |p| match (info.eval)(p) {
            Ok(s) if !s.singular => s.roots().map(|(l, u)| (l, u.to_vec())).collect(),
            _ => Vec::new(),
        }),
    }
}

/// The root of `roots` nearest to (λ, u) in the scaled distance, if it is unambiguous: every
/// other root at least ten times as far.
fn nearest(roots: &Roots, lambda: f64, u: &[f64], scale: &[f64]) -> Option<(f64, Vec<f64>)> {
    let distance = |(l, v): &(f64, Vec<f64>)| {
        v.iter()
            .zip(u)
            .zip(scale)
            .map(|((a, b), s)| ((a - b) / s).abs())
            .fold(((l - lambda) / lambda).abs(), f64::max)
    };
    let mut by_distance: Vec<(f64, &(f64, Vec<f64>))> =
        roots.iter().map(|r| (distance(r), r)).collect();
    by_distance.sort_by(|a, b| a.0.total_cmp(&b.0));
    match by_distance[..] {
        [(d, r), ..] if by_distance.get(1).is_none_or(|(e, _)| *e >= 10.0 * d) && d < 0.1 => {
            Some(r.clone())
        }
        _ => None,
    }
}

#[derive(Debug, Default)]
struct Tally {
    roots: usize,
    ill_conditioned: usize,
    /// A perturbed kernel run lost the root (it turned complex, or another root came as near).
    lost: usize,
    worst: f64,
}

/// The generated derivatives of every well-conditioned root of `k` on random inputs against
/// the kernel's own central differences; returns the tally.
fn check(k: &Kernel, seed: u64) -> Tally {
    let plan = k.input_kinds;
    let jacobian = kernels::find_jacobian(k.name)
        .unwrap_or_else(|| panic!("{} has a generated linearisation", k.name))
        .jacobian;
    let key = random::stream_key(seed, 0);
    let mut tally = Tally::default();
    for design in 0..DESIGNS {
        let p: Vec<f64> = plan
            .iter()
            .enumerate()
            .map(|(i, input)| random_input(*input, random::unit(key, design * 1000 + i as u64)))
            .collect();
        for (lambda, u) in (k.eval)(&p) {
            if lambda == 0.0 {
                continue;
            }
            let f = jacobian(&p, &u, lambda).unwrap_or_else(|e| panic!("{}: {e}", k.name));
            assert!(
                f.residual.iter().all(|r| r.is_finite()),
                "{}: residual {:?}",
                k.name,
                f.residual
            );
            let n = u.len();
            // The unknowns' scales: a location by 0.1 m at least, a stiffness by itself, λ.
            let scale: Vec<f64> = u
                .iter()
                .map(|v| v.abs().max(0.1))
                .chain([lambda.abs()])
                .collect();
            let m = DMatrix::from_fn(f.rows, n + 1, |i, j| f.d_unknown(i, j) * scale[j]);
            let Ok(root) = LinearisedRoot::equilibrated(
                condition_of(k.problem),
                m,
                DVector::from_vec(scale.clone()),
            ) else {
                tally.ill_conditioned += 1;
                continue;
            };
            if root.condition_number > WELL_CONDITIONED {
                tally.ill_conditioned += 1;
                continue;
            }
            tally.roots += 1;
            let mut generated = Vec::new();
            let mut differenced = Vec::new();
            let mut lost = false;
            for (i, input) in plan.iter().enumerate() {
                let column = DVector::from_fn(f.rows, |r, _| f.d_input(r, i));
                let g = root.derivative(&column);
                let t = typical(*input);
                let moved = |h: f64| -> Option<Vec<f64>> {
                    let at = |v: f64| {
                        let mut q = p.clone();
                        q[i] = v;
                        nearest(&(k.eval)(&q), lambda, &u, &scale)
                    };
                    let (lp, up) = at(p[i] + h)?;
                    let (lm, um) = at(p[i] - h)?;
                    Some(
                        up.iter()
                            .zip(&um)
                            .map(|(a, b)| (a - b) / (2.0 * h))
                            .chain([(lp - lm) / (2.0 * h)])
                            .collect(),
                    )
                };
                // Richardson's error is O(h⁴) times the root's higher derivatives, and the
                // kernels' roots carry ~1e-12 of rounding that the difference divides by h: a
                // step that moves the root by about 1e-4 of its scales balances the two.
                let moves = (0..=n).fold(0.0f64, |m, j| m.max((g[j] * t / scale[j]).abs()));
                let h = t * (1e-4 / moves).clamp(1e-6, 1e-3);
                let (Some(d1), Some(d2)) = (moved(h), moved(0.5 * h)) else {
                    lost = true;
                    break;
                };
                // Both in units of the unknowns' scales per typical change of the input.
                generated.push((0..=n).map(|j| g[j] * t / scale[j]).collect::<Vec<_>>());
                differenced.push(
                    (0..=n)
                        .map(|j| (4.0 * d2[j] - d1[j]) / 3.0 * t / scale[j])
                        .collect::<Vec<_>>(),
                );
            }
            if lost {
                tally.roots -= 1;
                tally.lost += 1;
                continue;
            }
            let size = generated
                .iter()
                .flatten()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            for (i, (g, d)) in generated.iter().zip(&differenced).enumerate() {
                for (j, (a, b)) in g.iter().zip(d).enumerate() {
                    let error = (a - b).abs() / size;
                    tally.worst = tally.worst.max(error);
                    assert!(
                        error <= AGREEMENT,
                        "{} design {design}, λ = {lambda}, cond {:.2e}: ∂(unknown {j})/∂{} \
                         generated {a:e} vs differenced {b:e} (relative {error:e})",
                        k.name,
                        root.condition_number,
                        k.inputs[i]
                    );
                }
            }
        }
    }
    eprintln!("{}: {tally:?}", k.name);
    tally
}

/// Every kernel of `problems` (closed-form and template) is checked, each on some
/// well-conditioned root.
fn check_family(problems: &[Problem]) {
    let mut all: Vec<Kernel> = kernels::KERNELS
        .iter()
        .filter(|k| problems.contains(&k.problem))
        .map(closed_form)
        .collect();
    all.extend(
        kernels::TEMPLATE_KERNELS
            .iter()
            .filter(|k| problems.contains(&k.problem))
            .map(template),
    );
    assert!(!all.is_empty());
    for (s, k) in all.iter().enumerate() {
        let tally = check(k, 15 + s as u64);
        assert!(
            tally.roots > 0,
            "{}: no well-conditioned root among {DESIGNS} random inputs ({tally:?})",
            k.name
        );
    }
}

#[test]
fn condition_i_derivatives_match_the_kernels_differences() {
    check_family(&[Problem::ConditionI]);
}

#[test]
fn frame_derivatives_match_the_kernels_differences() {
    check_family(&[Problem::Frame, Problem::FramePrinted]);
}

#[test]
fn least_squares_derivatives_match_the_kernels_differences() {
    check_family(&[Problem::LeastSquares]);
}

/// Every closed-form and template kernel has a linearisation, and nothing else does.
#[test]
fn every_kernel_has_exactly_one_linearisation() {
    let names: Vec<&str> = kernels::KERNELS
        .iter()
        .map(|k| k.name)
        .chain(kernels::TEMPLATE_KERNELS.iter().map(|k| k.name))
        .collect();
    assert_eq!(kernels::EQUATION_JACOBIANS.len(), names.len());
    for n in names {
        assert_eq!(
            kernels::EQUATION_JACOBIANS
                .iter()
                .filter(|j| j.kernel == n)
                .count(),
            1,
            "{n}"
        );
    }
}

/// The kernel path and the model path on the same root: ∂λ/∂q and ∂γ/∂q for every fixed
/// parameter, relative to the root's largest derivative in scaled units.
fn compare_paths(design: &GammaDesign, info: &'static kernels::KernelInfo) -> usize {
    let equations = KernelEquations::of_kernel(info).expect("a linearisation");
    let roots = kernel::solve(design, info).expect("roots");
    compare_roots(design, &kernel::selection_of(info), &equations, roots)
}

/// [`compare_paths`] on the roots `roots` of `selection` found by the kernel of `equations`.
fn compare_roots(
    design: &GammaDesign,
    selection: &Selection,
    equations: &KernelEquations,
    roots: Vec<Solution>,
) -> usize {
    let selection = selection.clone();
    let info = equations;
    let parameters = sensitivity::fixed_parameters(design, &selection);
    let mut compared = 0;
    for s in roots {
        let by_model =
            sensitivity::at_root(&s.design, &selection, s.lambda, &parameters).expect("model path");
        if by_model.condition_number > WELL_CONDITIONED {
            continue;
        }
        let by_kernel =
            kernel_sensitivity::at_root(&s.design, &selection, s.lambda, &parameters, equations)
                .expect("kernel path");
        compared += 1;
        // Scaled: per typical change of q, λ relative.
        let scaled = |r: &sensitivity::RootSensitivity| -> Vec<(String, Vec<f64>)> {
            let mut v: Vec<(String, Vec<f64>)> = r
                .parameters
                .iter()
                .map(|p| {
                    // The parameter's own scale: a thousand of its difference steps.
                    let t = 1e3 * perturb::step(&s.design, p.parameter, p.value);
                    (
                        p.parameter.to_string(),
                        p.d_solved
                            .iter()
                            .copied()
                            .chain([p.d_lambda / s.lambda])
                            .map(|d| d * t)
                            .collect(),
                    )
                })
                .collect();
            v.sort_by(|a, b| a.0.cmp(&b.0));
            v
        };
        let (a, b) = (scaled(&by_kernel), scaled(&by_model));
        let size = a
            .iter()
            .flat_map(|(_, v)| v)
            .fold(0.0f64, |m, v| m.max(v.abs()));
        for ((name, x), (other, y)) in a.iter().zip(&b) {
            assert_eq!(name, other);
            for (u, v) in x.iter().zip(y) {
                assert!(
                    (u - v).abs() <= 1e-6 * size,
                    "{}: ∂/∂{name}: kernel {u:e} vs model {v:e} (largest {size:e})",
                    info.name
                );
            }
        }
    }
    compared
}

#[test]
fn kernel_and_model_paths_agree_on_example_ii_designs() {
    let info = kernels::find("cond_i_example_ii_n4").unwrap();
    let key = random::stream_key(7, 0);
    let mut compared = 0;
    for d in 0..6u64 {
        let mut preset = presets::example_ii();
        let g = &mut preset.design;
        // Fixed mounts 1 and 3 moved by up to ±20 % (γ) and their stiffnesses by ±20 %.
        for (i, p) in sensitivity::fixed_parameters(g, &preset.selection)
            .into_iter()
            .filter(|p| matches!(p, SweepParameter::Gamma(_) | SweepParameter::Stiffness(_)))
            .enumerate()
        {
            let v = perturb::get(g, p).unwrap();
            let f = 1.0 + 0.4 * (random::unit(key, d * 100 + i as u64) - 0.5);
            perturb::set(g, p, v * f);
        }
        compared += compare_paths(g, info);
    }
    assert!(compared >= 6, "{compared} roots compared");
}

#[test]
fn kernel_and_model_paths_agree_on_example_iv() {
    let ii = presets::example_ii();
    let lowest = rollaxis::design::solver::solve(&ii.design, &ii.selection, false)
        .unwrap()
        .solutions[0]
        .design
        .clone();
    let iv = presets::example_iv(&lowest);
    let info = kernels::find("frame_example_iv_n4").unwrap();
    assert_eq!(kernel::selection_of(info), iv.selection);
    assert!(compare_paths(&iv.design, info) >= 1);
}

/// A template kernel's roots (principal stiffnesses of mounts 2 and 4 on Example II's lowest
/// root, which has them positive): the template's polynomial system linearised against the
/// assembled model.
#[test]
fn kernel_and_model_paths_agree_on_a_template_kernel() {
    let ii = presets::example_ii();
    let decoupled = rollaxis::design::solver::solve(&ii.design, &ii.selection, false)
        .unwrap()
        .solutions[0]
        .design
        .clone();
    let info = kernels::find_template("cond_i_stiffness_m2_m4_n4").unwrap();
    let equations = KernelEquations::of_template(info).unwrap();
    let roots = kernel::template_roots(&decoupled, info)
        .expect("roots")
        .solutions;
    let compared = compare_roots(
        &decoupled,
        &kernel::template_selection_of(info),
        &equations,
        roots,
    );
    assert!(compared >= 1, "{compared} roots compared");
}
