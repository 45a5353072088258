//! The generated crate's files around the kernels: its manifest, `src/lib.rs`, and each kernel
//! family's file (preamble, module doc, the family's items formatted by prettyplease).

use proc_macro2::TokenStream;

/// The manifest of the generated crate, `generated/Cargo.toml`.
pub fn manifest() -> String {
    format!(
        r#"{}
[package]
name = "rollaxis-kernels"
version = "0.1.0"
description = "The TRA decoupling kernels that `cargo xtask gen` derives with Symbolica (the runtime links only this code)"
edition.workspace = true
rust-version.workspace = true
license.workspace = true
publish = false

[dependencies]
rollaxis-kernel-support = {{ path = "../kernel-support" }}
"#,
        crate::preamble::toml()
    )
}

/// The path of a family's file, relative to the workspace root.
pub fn path(module: &str) -> Result<&'static str, String> {
    Ok(match module {
        "registry" => "generated/src/registry.rs",
        "condition_i" => "generated/src/condition_i.rs",
        "frame" => "generated/src/frame.rs",
        "least_squares" => "generated/src/least_squares.rs",
        "lu" => "generated/src/lu.rs",
        "template" => "generated/src/template.rs",
        "alignment" => "generated/src/alignment.rs",
        _ => return Err(format!("no file for the kernel family `{module}`")),
    })
}

/// The crate root, `generated/src/lib.rs`: the contract of the kernels, the lints their
/// straight-line code allows, the support crate and every family re-exported at the root (so
/// that callers and the registries name every item without a path). `internal` families (the
/// LU code) are imported for the other families only. Modules and imports are in rustfmt's
/// order, so that `cargo fmt --check` passes on the file as written.
pub fn lib_file(modules: &[&str], internal: &[&str]) -> String {
    let mut modules = modules.to_vec();
    modules.sort_unstable();
    let mut out = format!("{}\n{LIB_DOCS}", crate::preamble::rust());
    out.push_str(
        "#![allow(
    clippy::excessive_precision,
    clippy::unreadable_literal,
    clippy::too_many_lines,
    clippy::needless_range_loop,
    clippy::neg_cmp_op_on_partial_ord,
    clippy::many_single_char_names,
    clippy::float_cmp,
    clippy::assign_op_pattern,
    clippy::let_and_return,
    unused_mut
)]

pub use rollaxis_kernel_support::*;

// prettyplease formats the family files; rustfmt must leave them as `cargo xtask gen` wrote them.
",
    );
    for m in &modules {
        out.push_str(&format!("#[rustfmt::skip]\nmod {m};\n"));
    }
    out.push('\n');
    for m in modules.iter().filter(|m| !internal.contains(m)) {
        out.push_str(&format!("pub use {m}::*;\n"));
    }
    out.push_str("\n// Crate-internal: the other families call these.\n");
    for m in modules.iter().filter(|m| internal.contains(m)) {
        out.push_str(&format!("use {m}::*;\n"));
    }
    out
}

/// A family's file: the preamble, `doc` as the module doc, and its items. Items the kernel
/// code leaves private become `pub(crate)`, since the registries and the other families name
/// them from their own modules.
pub fn family_file(doc: &str, tokens: TokenStream) -> Result<String, String> {
    let text = quote::quote! {
        use crate::*;
        #tokens
    }
    .to_string();
    let mut parsed: syn::File =
        syn::parse_str(&text).map_err(|e| format!("generated code does not parse: {e}\n{text}"))?;
    for item in &mut parsed.items {
        let vis = match item {
            syn::Item::Fn(i) => &mut i.vis,
            syn::Item::Struct(i) => &mut i.vis,
            syn::Item::Static(i) => &mut i.vis,
            syn::Item::Const(i) => &mut i.vis,
            syn::Item::Enum(i) => &mut i.vis,
            syn::Item::Type(i) => &mut i.vis,
            _ => continue,
        };
        if matches!(vis, syn::Visibility::Inherited) {
            *vis = syn::parse_quote!(pub(crate));
        }
    }
    Ok(format!(
        "{}\n{}\n{}",
        crate::preamble::rust(),
        doc_lines(doc),
        super::comments::insert(&prettyplease::unparse(&parsed))?
    ))
}

/// `doc` as `//!` lines of at most 100 characters.
fn doc_lines(doc: &str) -> String {
    let mut out = String::new();
    let mut line = String::from("//!");
    for word in doc.split_whitespace() {
        if line.chars().count() + 1 + word.chars().count() > 100 {
            out.push_str(&line);
            out.push('\n');
            line = String::from("//!");
        }
        line.push(' ');
        line.push_str(word);
    }
    out.push_str(&line);
    out.push('\n');
    out
}

/// The crate documentation: what every kernel computes and the contract the runtime relies on.
const LIB_DOCS: &str = "\
//! Closed-form TRA decoupling kernels derived symbolically from the matrix model of
//! Liette, Dreyer and Singh (2014) by `rollaxis-derive`. See `generated/DERIVATION.md`.
//! Every file of this crate is written by `cargo xtask gen`; the hand-written support the
//! kernels call (lanes, LU, batch dispatch, template and sensitivity code) is the crate
//! `rollaxis-kernel-support`, re-exported here.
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
//!   `KernelInfo::inputs`; `KernelInfo::input_kinds` says what each is (a `KernelInput`:
//!   the quantity, its mount, body, axes or row, and its unit), and typed `…Input` structs
//!   carry the same values with units.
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
//! - `KERNELS` lists name, problem, equations, mount count, fixed/solved/input names and kinds,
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
//!   Their inputs are the other inertia entries in inertial coordinates
//!   (`AlignmentInfo::input_kinds`: `KernelInput::InertialInertia`).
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

";
