//! The linearisation entry points of the kernels' own equations (`<name>_equation_jacobian`,
//! listed in `EQUATION_JACOBIANS`): ∂F/∂(u, λ) and ∂F/∂p at a point, for the sensitivities of
//! a root. The per-kernel code is a call of a generic function of the support code
//! (`kernel-support/src/sensitivity.rs`) that runs the kernel's own straight-line entry code in forward mode.

use proc_macro2::TokenStream;
use quote::quote;

use super::meta::ident;

/// The name of kernel `name`'s linearisation entry point.
pub fn jacobian_name(name: &str) -> String {
    format!("{name}_equation_jacobian")
}

/// The `JacobianInfo` literal of kernel `name`, whose equations F are described by `equations`.
pub fn registry_entry(name: &str, equations: &str) -> TokenStream {
    let f = ident(&jacobian_name(name));
    quote! {
        JacobianInfo {
            kernel: #name,
            equations: #equations,
            jacobian: #f,
        }
    }
}
