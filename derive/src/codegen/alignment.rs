//! Kernels for the TRA alignment conditions (30a–c): every real solution branch of the three
//! chosen unknowns, evaluated as straight-line code from the exact solution.

use proc_macro2::TokenStream;
use quote::quote;
use symbolica::prelude::*;

use super::count;
use super::evaluator::{Numbers, emit_outputs, index};
use super::meta::{Input, ident};
use super::ops::Ops;
use super::terms::{Outputs, check_symbols, value};
use crate::alignment::{AlignmentSolution, alignment_conditions};

/// The kernel functions and registry entry of one alignment selection.
pub struct AlignmentKernel {
    pub name: String,
    pub solution: AlignmentSolution,
    pub inputs: Vec<Input>,
    pub ops: Ops,
    /// Operations of the equations (30a–c) the linearisation runs in forward mode.
    pub equation_ops: Ops,
    pub tokens: TokenStream,
    pub registry_entry: TokenStream,
}

/// Builds the kernel `name` for `solution`; `candidates` are the other inertia entries, in
/// order, of which those (30a–c) depend on become the inputs.
pub fn kernel(
    name: &str,
    note: &str,
    solution: AlignmentSolution,
    candidates: &[Input],
) -> Result<AlignmentKernel, String> {
    // Numerator and denominator as separate polynomials: shallow expressions for the
    // evaluator, and one division per value in the generated code.
    let mut out = Outputs::default();
    let mut slots: Vec<Vec<(Option<usize>, Option<usize>)>> = Vec::new();
    for (b, branch) in solution.branches.iter().enumerate() {
        out.comment(format!(
            "branch {}: numerator and denominator of {}",
            b + 1,
            solution.unknowns.join(", ")
        ));
        let mut row = Vec::new();
        for (k, e) in branch.values.iter().enumerate() {
            let (num, den) = split_fraction(e);
            row.push((
                out.push(&num, format!("num{b}_{k}")),
                out.push(&den, format!("den{b}_{k}")),
            ));
        }
        slots.push(row);
    }
    let used: Vec<Atom> = out.exprs().to_vec();
    let inputs: Vec<Input> = candidates
        .iter()
        .filter(|i| {
            used.iter()
                .any(|e| e.contains_symbol(crate::symbols::sym(&i.name)))
        })
        .cloned()
        .collect();
    let params = check_symbols(out.exprs(), &inputs)?;
    let emitted = emit_outputs(&out, &params, Numbers::F64)?;
    let statements = &emitted.statements;
    let mut pushes = TokenStream::new();
    for row in &slots {
        let v: Vec<TokenStream> = row
            .iter()
            .map(|(num, den)| {
                let (n, d) = (value(*num), value(*den));
                quote!(#n / #d)
            })
            .collect();
        pushes.extend(quote!(s.push([#(#v),*]);));
    }
    let n = index(inputs.len());
    let fn_ident = ident(name);
    let flat = ident(&format!("{name}_flat"));
    let core = ident(&format!("{name}_core"));
    let unknowns = &solution.unknowns;
    let input_names: Vec<&String> = inputs.iter().map(|i| &i.name).collect();
    let core_fn = quote! {
        fn #core(p: &[f64; #n]) -> AlignmentSolution {
            #statements
            let mut s = AlignmentSolution::empty();
            #pushes
            s
        }
    };
    let ops = count::ops(&core_fn)?;
    let doc = format!(
        " TRA alignment (30a–c) = (B7–B9) solved for {} — {note}. Inputs in order (inertial \
         coordinates, kg·m²): {}. {} solution branch(es), exact; a branch is reported when it is \
         finite. Operation count: {} (additions {}, multiplications {}, divisions {}).",
        unknowns.join(", "),
        input_names
            .iter()
            .map(|s| s.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        slots.len(),
        ops.total(),
        ops.additions,
        ops.multiplications,
        ops.divisions
    );
    let flat_doc =
        format!(" [`{name}`] over a flat slice in the order of its `AlignmentInfo::inputs`.");
    // (30a–c) themselves, over the inputs then the unknowns, generic over the lane type so
    // that the linearisation runs them in forward mode.
    let point: Vec<Input> = inputs
        .iter()
        .cloned()
        .chain(unknowns.iter().map(|u| {
            let unit = if u == crate::alignment::TAU {
                ""
            } else {
                "kg·m²"
            };
            Input::other(u.clone(), unit)
        }))
        .collect();
    let mut conditions = Outputs::as_is(&alignment_conditions(), |i| {
        format!("eq30{}", ["a", "b", "c"][i])
    });
    conditions.comment_at(0, "(30a–c): ρ'_n1,g1 det M'_g1 − τ ρ'_n1,g2 det M'_g2");
    let equation_params = check_symbols(conditions.exprs(), &point)?;
    let equation_code = emit_outputs(&conditions, &equation_params, Numbers::Lanes)?;
    let equation_statements = &equation_code.statements;
    let nq = index(point.len());
    let n_rows = index(equation_code.outputs);
    let n_unknowns = index(unknowns.len());
    let equations_fn = ident(&format!("{name}_equations"));
    let jacobian_fn = ident(&super::sensitivity::jacobian_name(name));
    let equation_fn = quote! {
        /// (30a–c), ρ'_n1,g1 det M'_g1 − τ ρ'_n1,g2 det M'_g2, at (inputs, unknowns).
        #[inline(always)]
        fn #equations_fn<V: Lane>(p: &[V; #nq]) -> [V; #n_rows] {
            #equation_statements
            o
        }
    };
    let tokens = quote! {
        #[doc = #doc]
        pub fn #fn_ident(inputs: &[f64; #n]) -> AlignmentSolution {
            #core(inputs)
        }

        #[doc = #flat_doc]
        pub fn #flat(inputs: &[f64]) -> Result<AlignmentSolution, KernelError> {
            Ok(#core(&check_inputs::<#n>(inputs)?))
        }

        #core_fn

        #equation_fn

        fn #jacobian_fn(inputs: &[f64], solved: &[f64]) -> Result<EquationJacobian, JacobianError> {
            alignment_jacobian::<#n, #n_unknowns, #nq>(inputs, solved, #equations_fn)
        }
    };
    let (a, m, d) = (
        index(ops.additions),
        index(ops.multiplications),
        index(ops.divisions),
    );
    let input_kinds = super::meta::kinds_tokens(&inputs)?;
    let registry_entry = quote! {
        AlignmentInfo {
            name: #name,
            unknowns: &[#(#unknowns),*],
            inputs: &[#(#input_names),*],
            input_kinds: &[#(#input_kinds),*],
            operation_count: OperationCount { additions: #a, multiplications: #m, divisions: #d, square_roots: 0 },
            eval: #flat,
            jacobian: #jacobian_fn,
        }
    };
    Ok(AlignmentKernel {
        name: name.to_string(),
        solution,
        inputs,
        ops,
        equation_ops: count::ops(&equation_fn)?,
        tokens,
        registry_entry,
    })
}

/// Numerator and denominator of a rational expression, each expanded.
fn split_fraction(e: &Atom) -> (Atom, Atom) {
    let vars: Vec<Symbol> = {
        let mut v: Vec<Symbol> = e.get_all_symbols(false).into_iter().collect();
        v.sort_by(|a, b| a.get_name().cmp(b.get_name()));
        v
    };
    let map = std::sync::Arc::new(
        vars.into_iter()
            .map(PolyVariable::Symbol)
            .collect::<Vec<_>>(),
    );
    let r: RationalPolynomial<Z, u16> = e.to_rational_polynomial(&Q, &Z, Some(map));
    (
        r.numerator.to_expression().expand(),
        r.denominator.to_expression().expand(),
    )
}
