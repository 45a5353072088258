//! What generation builds before anything is written: the kernels of each kind and the
//! refused selections, each with what the report needs to know about it. `generate` builds
//! them, `codegen` and `report` read them.

use proc_macro2::TokenStream;

use crate::closed_form::{AffineSystem, Refusal};
use crate::codegen::meta::KernelMeta;
use crate::codegen::template::TemplateKernel;
use crate::least_squares::LeastSquares;
use crate::spec::KernelSpec;
use crate::template::{NoTemplate, TemplatePlan};

/// A closed-form kernel with what the report needs to know about it.
pub struct AffineKernel {
    pub plan: AffineSystem,
    pub meta: KernelMeta,
    pub tokens: TokenStream,
}

/// A refused selection and why: no closed form, and no finite set of solutions.
pub struct RefusedSelection {
    pub spec: KernelSpec,
    pub refusal: Refusal,
    pub no_template: NoTemplate,
}

/// A selection without a closed form, solved by an elimination template.
pub struct TemplateSelection {
    pub spec: KernelSpec,
    /// Why the closed form does not apply.
    pub refusal: Refusal,
    pub plan: TemplatePlan,
    pub kernel: TemplateKernel,
}

/// A least-squares kernel with its derivation.
pub struct LeastSquaresKernel {
    pub spec: KernelSpec,
    pub derivation: LeastSquares,
    pub meta: KernelMeta,
    pub tokens: TokenStream,
}
