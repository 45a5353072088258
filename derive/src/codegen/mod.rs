//! Code generation: Rust source for the kernels, emitted with proc-macro2/quote, parsed back
//! with syn and formatted with prettyplease.

pub mod affine;
pub mod alignment;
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

/// The support code shared by all kernels, copied verbatim (with its comments) after the
/// formatted kernels: solution and registry types, the least-squares kernels' Gram matrix and
/// roots (`support`), lane arithmetic for one design or a block of designs (`lanes`), the
/// lane-generic LU, roots and Newton step of the exact-condition kernels (`affine`), the
/// batched driver (`batch`), the template kernels' support (`template`) and the
/// linearisations of every kernel's equations in forward mode (`sensitivity`).
const SUPPORT: [&str; 6] = [
    include_str!("support.rs.in"),
    include_str!("lanes.rs.in"),
    include_str!("affine.rs.in"),
    include_str!("batch.rs.in"),
    include_str!("template.rs.in"),
    include_str!("sensitivity.rs.in"),
];

/// The complete `generated/kernels.rs`: module docs, support code, registry and kernels.
pub fn kernels_file(
    kernels: &[(meta::KernelMeta, TokenStream)],
    templates: &[crate::artefact::TemplateSelection],
    alignment: &[alignment::AlignmentKernel],
) -> Result<String, String> {
    let template_entries: Vec<&TokenStream> =
        templates.iter().map(|t| &t.kernel.registry_entry).collect();
    let template_bodies: Vec<&TokenStream> = templates.iter().map(|t| &t.kernel.tokens).collect();
    let entries: Vec<TokenStream> = kernels.iter().map(|(m, _)| m.registry_entry()).collect();
    let bodies: Vec<&TokenStream> = kernels.iter().map(|(_, t)| t).collect();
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
    let file = quote! {
        //! Closed-form TRA decoupling kernels derived symbolically from the matrix model of
        //! Liette, Dreyer and Singh (2014) by `rollaxis-derive`. See `generated/DERIVATION.md`.
        //!
        //! Each exact-condition kernel evaluates the entries of its derived linear system as
        //! straight-line code, solves the fixed-size system by LU, takes every real root λ of
        //! the final quadratic, and refines each root by one Newton step in (x, λ) on its own
        //! equations (evaluated from the derived entries, not from the expanded quadratic), so
        //! that the result is backward stable. Only core/std; no allocation, no panics on any
        //! input, never NaN in the output.
        //!
        //! Contract (stable; the design solver dispatches on it):
        //! - Unknowns and fixed locations are position components in Γ_TRA in metres:
        //!   `rx_m1` is r^x_g1,m1 (powertrain mounts, from the powertrain c.g.), `ry_b2` is
        //!   r^y_g2,b2 (frame mounts, from the frame c.g.). λ (rad²/s²) is always solved.
        //!   The mapping γ ↔ r of Eq. (25) is the caller's.
        //! - Inputs, per mount with no identical-mount assumption: the entries of K_mi in Γ_TRA
        //!   that the problem needs (`kyy_m1`, `kzz_m1`, `kyz_m1` in the mounting plane, where
        //!   k_xy = k_xz = 0 structurally), the fixed locations, the inertia entries of the
        //!   Eq. (2b) layout in Γ_TRA (`ixy_g1` is I_xy with M_12 = −I_xy), r_g1,g2 (least
        //!   squares), the known column K_g2,m q_TRA rows 2–6 (`k24_g2m` …, frame problem) and
        //!   the γ scales `s_ry_m1` … (metres per unit γ, least squares). The order is
        //!   `KernelInfo::inputs`; typed `…Input` structs carry the same values with units.
        //! - Output: `Solution` with every real root λ (ascending) and the solved locations in
        //!   `KernelInfo::solved` order, `complex_roots` when the quadratic has none, `singular`
        //!   when the linear system is singular; never NaN. Positive roots are Ω² = λ.
        //! - Batched (every kernel of `KERNELS`): `KernelInfo::eval_batch` takes one input column
        //!   per name of `KernelInfo::inputs` (one value per design) and writes into a
        //!   caller-provided `BatchOutput`: λ of root r of design d at `[r * n + d]`, location j
        //!   at `[(r * n_solved + j) * n + d]`, a `DesignStatus` per design (number of roots,
        //!   complex, singular, non-finite input). Typed `…Batch` structs carry the columns with
        //!   units. The kernel code is generic over a lane type and runs for one design or for
        //!   blocks of 2, 4 or 8 designs (SSE2, AVX2+FMA, AVX-512F, detected at run time; the
        //!   binary needs only baseline x86-64), so every design gets the scalar result bit for
        //!   bit. `eval_batch_on` picks the instruction set.
        //! - `KERNELS` lists name, problem, equations, mount count, fixed/solved/input names,
        //!   rank/nullity and operation count; `eval` is the flat entry point, `find` looks up.
        //! - Least squares: A_γ is rank deficient (see `rank`, `nullity`); the kernel solves the
        //!   reduced 4×4 normal equations in (P2, P3, P5, P6), returns the minimum-norm locations
        //!   in γ (r = s γ) and λ from (17d); `null_space` gives a basis in the locations. Its
        //!   solves pivot by selects as the LU does, so it is lane-generic and batched too.
        //! - `EQUATION_JACOBIANS`: per closed-form, least-squares and template kernel, its own
        //!   equations F(u, λ; p) linearised at a point (∂F/∂(u, λ), ∂F/∂p for every input),
        //!   by the kernel's entry code run in forward mode (dual numbers): the sensitivities of
        //!   a root are ∂(u, λ)/∂p = −[∂F/∂u ∂F/∂λ]⁻¹ ∂F/∂p.
        //! - `ALIGNMENT_KERNELS`: the TRA alignment conditions (30a–c) for three unknowns among
        //!   τ and the frame inertia in inertial coordinates; τ < 0 means antiparallel axes.
        //!   `AlignmentInfo::jacobian` linearises (30a–c) at a solution in the same way (their
        //!   code in forward mode; no λ), for ∂u/∂p = −(∂F/∂u)⁻¹ ∂F/∂p.
        //! - `TEMPLATE_KERNELS`: selections with finitely many solutions but no closed form,
        //!   solved by an elimination template (coefficients, template fill and elimination in
        //!   fixed pivot orders as straight-line code, LU with partial pivoting when their
        //!   pivots are too small, action matrix, its real eigenpairs, one or two Newton steps
        //!   per real root).
        //!   `eval` returns a `TemplateSolution` with every real root (solved names, then λ);
        //!   `eval_batch` takes input columns and gives each design `eval`'s result bit for
        //!   bit (the coefficients a block of designs at a time, the rest per design).
        #![allow(
            clippy::excessive_precision,
            clippy::unreadable_literal,
            clippy::too_many_lines,
            clippy::needless_range_loop,
            clippy::neg_cmp_op_on_partial_ord,
            clippy::many_single_char_names,
            clippy::float_cmp,
            clippy::assign_op_pattern,
            unused_mut
        )]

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

        #(#bodies)*

        #(#lu_functions)*

        #(#template_bodies)*

        #(#alignment_bodies)*
    };
    let text = file.to_string();
    let parsed: syn::File =
        syn::parse_str(&text).map_err(|e| format!("generated code does not parse: {e}\n{text}"))?;
    let mut out = format!(
        "{}\n{}",
        crate::preamble::rust(),
        prettyplease::unparse(&parsed)
    );
    for part in SUPPORT {
        syn::parse_file(part).map_err(|e| format!("support code does not parse: {e}"))?;
        out.push('\n');
        out.push_str(part);
    }
    Ok(out)
}
