//! `cargo xtask gen`: every generated file from the spec, deterministically.

use proc_macro2::TokenStream;

use crate::artefact::{AffineKernel, LeastSquaresKernel, RefusedSelection, TemplateSelection};
use crate::closed_form::Refusal;
use crate::codegen::template::TemplateMeta;
use crate::codegen::{affine, kernel_crate, meta::KernelMeta};
use crate::problem::Plane;
use crate::selection::{Selection, plan_expressions};
use crate::spec::{KernelSpec, ProblemKind, SpecFile};
use crate::template::NoTemplate;

/// A generated file, its path relative to the workspace root.
pub struct GeneratedFile {
    pub path: &'static str,
    pub contents: String,
}

/// The template kernel of `spec`, whose closed form was refused with `refusal`.
pub fn template_kernel(spec: &KernelSpec, refusal: Refusal) -> Result<TemplateSelection, String> {
    let selection = Selection::new(spec)?;
    let plan = crate::template::plan(&selection.system.equations, &spec.solved).map_err(|e| {
        format!(
            "kernel `{}` has no closed form ({}) and no template: {e}",
            spec.name, refusal.reason
        )
    })?;
    let coefficients: Vec<symbolica::prelude::Atom> = plan
        .system
        .equations
        .iter()
        .flat_map(|e| e.terms.iter().map(|(_, c)| c.clone()))
        .collect();
    let inputs = selection.inputs(&coefficients, false);
    let (variant, what, body) = problem_words(spec);
    let t = &plan.template;
    let doc = vec![
        format!(
            "{what} for {} {body} mounts ({:?} plane){} — elimination-template kernel.",
            spec.mounts,
            spec.plane,
            note_suffix(spec)
        ),
        format!(
            "No closed form ({}). The {} equations {} have {} solutions over C generically (Gröbner basis over Z_p, grevlex, checked over several primes and instances);{} template {}×{} (shifted equations × monomials: {} excessive, {} reducible, {} basis), action: a fixed linear form of two unknowns.",
            refusal.reason,
            plan.system.equations.len(),
            plan.system
                .equations
                .iter()
                .map(|e| e.label.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            plan.solutions(),
            match &plan.reduction {
                Some(r) => format!(
                    " {} solved first from the equations linear in every unknown (affine in the others, substituted into the rest);",
                    r.eliminated
                        .iter()
                        .map(|&i| plan.system.unknowns[i].as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                None => String::new(),
            },
            t.rows.len(),
            t.columns().len(),
            t.excessive.len(),
            t.reducible.len(),
            t.basis.len(),
        ),
        "Non-dimensionalised (lengths by the largest fixed location, λ by k L²/I), filled and eliminated in a pivot order fixed at gen time (a second fixed order, then LU with partial pivoting, when a pivot is below 1e-6 of its column); the action matrix is a fixed linear form of the multiplication matrices of two unknowns (one unknown may take the same value at every solution), its real eigenvalues give the real roots, its eigenvectors the unknowns; each real root gets one Newton step on the selection's own equations, a second where the first still moved it by more than 1e-9, and is kept only if its residual vanishes.".to_string(),
        format!("Fixed: {}.", selection.fixed.join(", ")),
        format!("Solved: {}, λ.", spec.solved.join(", ")),
        format!(
            "Inputs in order: {}.",
            inputs
                .iter()
                .map(|i| format!("{} [{}]", i.name, i.readable_unit()))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    ];
    let kernel = crate::codegen::template::kernel(
        &plan,
        &TemplateMeta {
            name: &spec.name,
            problem: variant,
            n_mounts: spec.mounts,
            general_plane: spec.plane == Plane::General,
            fixed: &selection.fixed,
            solved: &spec.solved,
            inputs: &inputs,
            doc,
        },
    )?;
    Ok(TemplateSelection {
        spec: spec.clone(),
        refusal,
        plan,
        kernel,
    })
}

/// ` — note` for a doc line, or nothing when the spec has no note.
fn note_suffix(spec: &KernelSpec) -> String {
    if spec.note.is_empty() {
        String::new()
    } else {
        format!(" — {}", spec.note)
    }
}

fn problem_words(spec: &KernelSpec) -> (&'static str, &'static str, &'static str) {
    match spec.problem {
        ProblemKind::ConditionI => ("ConditionI", "Condition (i), Eq. (16a)", "powertrain"),
        ProblemKind::Frame => ("Frame", "Decoupled-frame conditions (31a–e)", "frame"),
        ProblemKind::FramePrinted => (
            "FramePrinted",
            "Decoupled-frame conditions (31a–e) as printed (translational rows from −K_g1,g2, Eq. 14)",
            "frame",
        ),
        ProblemKind::LeastSquares => (
            "LeastSquares",
            "Least squares of (i) and (ii)",
            "powertrain",
        ),
    }
}

/// Builds the closed-form kernel of `spec` (condition (i) or frame problem).
pub fn affine_kernel(spec: &KernelSpec) -> Result<AffineKernel, String> {
    let selection = Selection::new(spec)?;
    let plan = selection
        .closed_form()
        .map_err(|r| format!("kernel `{}` has no closed form: {r}", spec.name))?;
    let inputs = selection.inputs(&plan_expressions(&plan), false);
    let (core, ops, breakdown) = affine::core(&spec.name, &plan, &inputs)?;
    let (variant, what, body) = problem_words(spec);
    let mut doc = vec![format!(
        "{what} for {} {body} mounts ({:?} plane){}.",
        spec.mounts,
        spec.plane,
        note_suffix(spec)
    )];
    doc.push(format!(
        "Linear rows {} give A x = b0 + λ b1 (generic rank {}); {} is then a quadratic in λ for x = x0 + λ x1. Each real root is refined by one Newton step in (x, λ) on these equations, evaluated from the derived entries, so that the result is backward stable.",
        plan.linear_rows.join(", "),
        plan.rank,
        plan.final_row.label
    ));
    if !selection.system.null_rows.is_empty() {
        doc.push(format!(
            "Identically zero and not an equation: {}.",
            selection.system.null_rows.join(", ")
        ));
    }
    let meta = KernelMeta {
        name: spec.name.clone(),
        problem: variant,
        equations: format!(
            "{} linear, {} quadratic",
            plan.linear_rows.join(", "),
            plan.final_row.label
        ),
        n_mounts: spec.mounts,
        fixed: selection.fixed.clone(),
        solved: spec.solved.clone(),
        inputs,
        ops,
        ops_breakdown: breakdown,
        rank: plan.rank,
        nullity: spec.solved.len() - plan.rank,
        has_null_space: false,
        lu: Some(spec.solved.len()),
        pivoted_solves: Vec::new(),
        doc,
    };
    let tokens = meta.entry_points(core, None);
    Ok(AffineKernel { plan, meta, tokens })
}

/// Builds the least-squares kernel of `spec` (Example III).
pub fn least_squares_kernel(spec: &KernelSpec) -> Result<LeastSquaresKernel, String> {
    let derivation = crate::least_squares::derive(spec.mounts, &spec.solved)
        .map_err(|e| format!("kernel `{}`: {e}", spec.name))?;
    let selection = Selection::new(spec)?;
    let mut used: Vec<symbolica::prelude::Atom> = derivation.l.iter().flatten().cloned().collect();
    used.extend(derivation.c0.iter().cloned());
    used.extend(derivation.c1.iter().cloned());
    used.extend(derivation.d.iter().flatten().cloned());
    used.extend(derivation.p.iter().cloned());
    used.push(derivation.final_row.constant.clone());
    used.extend(
        derivation
            .final_row
            .quadratic
            .iter()
            .map(|(_, _, e)| e.clone()),
    );
    used.push(derivation.final_row.lambda.clone());
    used.extend(derivation.null_basis.iter().flatten().cloned());
    let inputs = selection.inputs(&used, true);
    let core = crate::codegen::least_squares::core(&spec.name, &derivation, &inputs)?;
    let (null_body, _, null_solve) =
        crate::codegen::least_squares::null_space(&derivation, &inputs)?;
    let nullity = spec.solved.len() - derivation.rank;
    let doc = vec![
        format!(
            "Least squares of conditions (i) and (ii) with (20), P4 = λ I_x1 held, for {} powertrain mounts in the mounting plane{}.",
            spec.mounts,
            note_suffix(spec)
        ),
        format!(
            "J = ½ Σ ψ_p² over ψ1–ψ7 (rows (17b), (17c), (17e), (17f) and rows 4–6 of (16b)); its normal equations A x = Y have generic rank {} (nullity {nullity}) because ψ depends on x only through P2, P3, P5, P6. The kernel solves the reduced normal equations L^T L p = −L^T c(λ) (4×4), takes the minimum-norm locations in γ scaling (r = s γ, inputs s_·) with D_γ γ = p − p_fixed, then (17d), P4 = λ I_x1, as a quadratic in λ.",
            derivation.rank
        ),
        "The null space of A in the locations is available through `KernelInfo::null_space`."
            .to_string(),
    ];
    let meta = KernelMeta {
        name: spec.name.clone(),
        problem: "LeastSquares",
        equations: "ψ1–ψ7 of (i), (ii) with (20), P4 = λ I_x1 held; (17d) quadratic".to_string(),
        n_mounts: spec.mounts,
        fixed: derivation.fixed.clone(),
        solved: spec.solved.clone(),
        inputs,
        ops: core.ops,
        ops_breakdown: core.breakdown,
        rank: derivation.rank,
        nullity,
        has_null_space: nullity > 0,
        lu: None,
        pivoted_solves: if nullity > 0 {
            vec![core.solve, null_solve]
        } else {
            vec![core.solve]
        },
        doc,
    };
    let null_core = (nullity > 0).then_some(null_body);
    let tokens = meta.entry_points(core.tokens, null_core);
    Ok(LeastSquaresKernel {
        spec: spec.clone(),
        derivation,
        meta,
        tokens,
    })
}

/// Everything `cargo xtask gen` writes, from the text of `xtask/kernels.toml`.
pub fn generate(spec_text: &str) -> Result<Vec<GeneratedFile>, String> {
    let spec = SpecFile::parse(spec_text)?;
    let mut kernels: Vec<(KernelMeta, TokenStream)> = Vec::new();
    let mut affine_kernels = Vec::new();
    let mut ls_kernels: Vec<LeastSquaresKernel> = Vec::new();
    let mut templates: Vec<TemplateSelection> = Vec::new();
    for k in &spec.kernel {
        match k.problem {
            ProblemKind::ConditionI | ProblemKind::Frame | ProblemKind::FramePrinted => {
                match Selection::new(k)?.closed_form() {
                    Ok(_) => {
                        let built = affine_kernel(k)?;
                        kernels.push((built.meta.clone(), built.tokens.clone()));
                        affine_kernels.push(built);
                    }
                    Err(refusal) => templates.push(template_kernel(k, refusal)?),
                }
            }
            ProblemKind::LeastSquares => {
                let built = least_squares_kernel(k)?;
                kernels.push((built.meta.clone(), built.tokens.clone()));
                ls_kernels.push(built);
            }
        }
    }
    let mut refused = Vec::new();
    for r in &spec.refused {
        let selection = Selection::new(r)?;
        match selection.closed_form() {
            Ok(_) => {
                return Err(format!(
                    "`{}` is listed as refused but has a closed form",
                    r.name
                ));
            }
            Err(refusal) => match crate::template::plan(&selection.system.equations, &r.solved) {
                Ok(p) if r.unstable.is_some() => refused.push(RefusedSelection {
                    spec: r.clone(),
                    refusal,
                    no_template: NoTemplate::Unstable {
                        solutions: p.solutions(),
                        reason: r.unstable.clone().unwrap_or_default(),
                    },
                }),
                Ok(p) => {
                    return Err(format!(
                        "`{}` is listed as refused but has {} solutions: make it a kernel",
                        r.name,
                        p.solutions()
                    ));
                }
                Err(no_template) => refused.push(RefusedSelection {
                    spec: r.clone(),
                    refusal,
                    no_template,
                }),
            },
        }
    }
    let mut alignment = Vec::new();
    for a in &spec.alignment {
        let solution = crate::alignment::solve(&a.unknowns)
            .map_err(|e| format!("alignment `{}`: {e}", a.name))?;
        let inputs: Vec<crate::codegen::meta::Input> = [
            crate::symbols::Body::Powertrain,
            crate::symbols::Body::Frame,
        ]
        .into_iter()
        .flat_map(|b| crate::symbols::InertiaEntry::ALL.map(|e| (b, e)))
        .map(|(body, entry)| {
            let kind = rollaxis_kernel_support::KernelInput::InertialInertia { body, entry };
            let name = crate::alignment::inertial_name(entry, body);
            crate::codegen::meta::Input::of_kind(name, kind)
        })
        .filter(|i| !a.unknowns.contains(&i.name))
        .collect();
        alignment.push(crate::codegen::alignment::kernel(
            &a.name, &a.note, solution, &inputs,
        )?);
    }
    let example_iii = ls_kernels
        .iter()
        .find(|k| k.spec.mounts == 4)
        .map(|k| &k.derivation);
    let proof = crate::theorem::singular_p()?;
    if let Some(ls) = example_iii {
        crate::theorem::normal_equations_factor(ls)?;
    }
    let report = crate::report::render(
        &proof,
        &affine_kernels,
        &ls_kernels,
        &templates,
        &refused,
        example_iii,
        &alignment,
    );
    let mut files: Vec<GeneratedFile> = kernel_crate(&kernels, &templates, &alignment)?
        .into_iter()
        .map(|(path, contents)| GeneratedFile { path, contents })
        .collect();
    files.push(GeneratedFile {
        path: "generated/DERIVATION.md",
        contents: report,
    });
    Ok(files)
}
