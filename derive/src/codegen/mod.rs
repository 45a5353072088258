//! Code generation: Rust source for the kernels, emitted with proc-macro2/quote, parsed back
//! with syn and formatted with prettyplease.

pub mod affine;
pub mod alignment;
pub mod comments;
pub mod count;
mod crate_files;
pub mod evaluator;
pub mod final_row;
pub mod least_squares;
pub mod lu;
pub mod meta;
pub mod ops;
pub mod sensitivity;
pub mod template;
pub mod template_elim;
pub mod template_residuals;
pub mod terms;

use proc_macro2::TokenStream;
use quote::quote;

use crate_files::{family_file, lib_file, manifest};

/// Every file of the generated crate `generated/` (package `rollaxis-kernels`), paths relative
/// to the workspace root: its manifest, `src/lib.rs` (crate docs, the support crate re-exported,
/// one module per kernel family), the registries and one file per family.
pub fn kernel_crate(
    kernels: &[(meta::KernelMeta, TokenStream)],
    templates: &[crate::artefact::TemplateSelection],
    alignment: &[alignment::AlignmentKernel],
) -> Result<Vec<(&'static str, String)>, String> {
    let template_entries: Vec<&TokenStream> =
        templates.iter().map(|t| &t.kernel.registry_entry).collect();
    let template_bodies: Vec<&TokenStream> = templates.iter().map(|t| &t.kernel.tokens).collect();
    let entries: Vec<TokenStream> = kernels
        .iter()
        .map(|(m, _)| m.registry_entry())
        .collect::<Result<_, _>>()?;
    let alignment_entries: Vec<&TokenStream> =
        alignment.iter().map(|k| &k.registry_entry).collect();
    let alignment_bodies: Vec<&TokenStream> = alignment.iter().map(|k| &k.tokens).collect();
    let jacobian_entries: Vec<TokenStream> = kernels
        .iter()
        .map(|(m, _)| {
            let equations = if m.problem == "LeastSquares" {
                "x − (x0 + λ x1) (the minimum-norm solution of the normal equations at λ), (17d)"
            } else {
                m.equations.as_str()
            };
            sensitivity::registry_entry(&m.name, equations)
        })
        .chain(templates.iter().map(|t| {
            let labels: Vec<&str> = t
                .plan
                .system
                .equations
                .iter()
                .map(|e| e.label.as_str())
                .collect();
            sensitivity::registry_entry(
                &t.spec.name,
                &format!("{} in the solved values and λ", labels.join(", ")),
            )
        }))
        .collect();
    let mut lu_sizes: Vec<usize> = kernels.iter().filter_map(|(m, _)| m.lu).collect();
    lu_sizes.sort_unstable();
    lu_sizes.dedup();
    let mut pivoted_sizes: Vec<(usize, usize)> = kernels
        .iter()
        .flat_map(|(m, _)| m.pivoted_solves.iter().copied())
        .collect();
    pivoted_sizes.sort_unstable();
    pivoted_sizes.dedup();
    let lu_functions: Vec<TokenStream> = lu_sizes
        .into_iter()
        .map(lu::functions)
        .chain(
            pivoted_sizes
                .into_iter()
                .map(|(n, m)| lu::pivoted_solve(n, m)),
        )
        .collect();
    let family = |problems: &[&str]| -> Vec<&TokenStream> {
        kernels
            .iter()
            .filter(|(m, _)| problems.contains(&m.problem))
            .map(|(_, t)| t)
            .collect()
    };
    let condition_i = family(&["ConditionI"]);
    let frame = family(&["Frame", "FramePrinted"]);
    let least_squares = family(&["LeastSquares"]);
    let registry = quote! {
        /// Every generated kernel, for dispatch by name.
        pub static KERNELS: &[KernelInfo] = &[#(#entries),*];

        /// Every generated elimination-template kernel (selections with finitely many solutions
        /// and no closed form), for dispatch by name.
        pub static TEMPLATE_KERNELS: &[TemplateInfo] = &[#(#template_entries),*];

        /// The linearisation of every closed-form, least-squares and template kernel's own
        /// equations F(u, λ; p) = 0 (∂F/∂(u, λ) and ∂F/∂p at a point), for the sensitivities
        /// of its roots.
        pub static EQUATION_JACOBIANS: &[JacobianInfo] = &[#(#jacobian_entries),*];

        /// Every generated TRA alignment kernel (Eqs. 30a–c), for dispatch by name.
        pub static ALIGNMENT_KERNELS: &[AlignmentInfo] = &[#(#alignment_entries),*];

        /// The kernel called `name`.
        pub fn find(name: &str) -> Option<&'static KernelInfo> {
            KERNELS.iter().find(|k| k.name == name)
        }

        /// The template kernel called `name`.
        pub fn find_template(name: &str) -> Option<&'static TemplateInfo> {
            TEMPLATE_KERNELS.iter().find(|k| k.name == name)
        }

        /// The linearisation of the kernel called `name`.
        pub fn find_jacobian(name: &str) -> Option<&'static JacobianInfo> {
            EQUATION_JACOBIANS.iter().find(|k| k.kernel == name)
        }
    };
    let families = [
        (
            "registry",
            "The registries: every kernel by name, with its inputs, outputs and entry points.",
            registry,
        ),
        (
            "condition_i",
            "Exact-condition kernels of condition (i), Eq. (16a), for the powertrain mounts (Example II).",
            quote! { #(#condition_i)* },
        ),
        (
            "frame",
            "Exact-condition kernels of the decoupled-frame conditions (31a–e), derived and as printed (Example IV).",
            quote! { #(#frame)* },
        ),
        (
            "least_squares",
            "Least-squares kernels of conditions (i) and (ii) (Example III, Appendix A).",
            quote! { #(#least_squares)* },
        ),
        (
            "lu",
            "The fixed-size LU factorisations and pivoted solves of the kernels' linear systems.",
            quote! { #(#lu_functions)* },
        ),
        (
            "template",
            "Elimination-template kernels: selections with finitely many solutions and no closed form.",
            quote! { #(#template_bodies)* },
        ),
        (
            "alignment",
            "TRA alignment kernels, Eqs. (30a–c).",
            quote! { #(#alignment_bodies)* },
        ),
    ];
    let mut files = vec![
        ("generated/Cargo.toml", manifest()),
        (
            "generated/src/lib.rs",
            lib_file(
                &families.iter().map(|(m, _, _)| *m).collect::<Vec<_>>(),
                &["lu"],
            ),
        ),
    ];
    for (module, doc, tokens) in families {
        files.push((crate_files::path(module)?, family_file(doc, tokens)?));
    }
    Ok(files)
}
