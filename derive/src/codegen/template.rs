//! Template kernels: the coefficients of the selection's equations, the elimination of the
//! template in its fixed pivot order and the equations with their Jacobian as straight-line
//! code, and the static tables of the template (the scatter of the coefficients into the dense
//! template for the pivoted path, the action matrix and the read-out of the unknowns in the
//! quotient basis). The eigen-decomposition and the Newton polish around them are the support
//! code's `solve_template`.

use std::collections::{BTreeMap, BTreeSet};

use proc_macro2::TokenStream;
use quote::quote;

use super::evaluator::{Numbers, emit_outputs, index};
use super::meta::{Input, ident};
use super::template_elim::elimination_body;
use super::template_residuals::{relative_residual_body, residuals_body};
use super::terms::Outputs;
use crate::template::TemplatePlan;
use crate::template::build::times;
use crate::template::fixed_order::FixedOrder;
use crate::template::system::Monomial;

/// Unknowns a template kernel may have (solved names and λ): `MAX_TEMPLATE_UNKNOWNS`.
const MAX_UNKNOWNS: usize = 8;

/// Equations and template columns the support code has room for: `MAX_TEMPLATE_EQUATIONS`,
/// `MAX_TEMPLATE_COLUMNS`.
const MAX_EQUATIONS: usize = 8;
const MAX_COLUMNS: usize = 256;

/// Solutions (the action matrix's size) the support code has room for: `MAX_TEMPLATE_ROOTS`.
const MAX_ROOTS: usize = 8;

/// Coefficients of the equations and entries of the reducible monomials in the basis the
/// support code has room for: `MAX_TEMPLATE_COEFFICIENTS`, `MAX_TEMPLATE_REDUCED`.
const MAX_COEFFICIENTS: usize = 64;
const MAX_REDUCED: usize = 32;

/// A template kernel's tokens and registry entry.
pub struct TemplateKernel {
    pub tokens: TokenStream,
    pub registry_entry: TokenStream,
    /// Inputs of the flat entry point.
    pub n_inputs: usize,
}

fn reduced(m: &Monomial, plan: &TemplatePlan) -> Result<TokenStream, String> {
    let t = &plan.template;
    if let Some(b) = t.basis.iter().position(|x| x == m) {
        let b = index(b);
        return Ok(quote!(Reduced::Basis(#b)));
    }
    if let Some(i) = t.reducible.iter().position(|x| x == m) {
        let i = index(i);
        return Ok(quote!(Reduced::Reducible(#i)));
    }
    Err(format!("monomial {m:?} is neither basis nor reducible"))
}

/// What the registry says about a template kernel besides its tables.
pub struct TemplateMeta<'a> {
    pub name: &'a str,
    pub problem: &'static str,
    pub n_mounts: usize,
    pub general_plane: bool,
    pub fixed: &'a [String],
    pub solved: &'a [String],
    pub inputs: &'a [Input],
    pub doc: Vec<String>,
}

pub fn kernel(plan: &TemplatePlan, meta: &TemplateMeta) -> Result<TemplateKernel, String> {
    let system = &plan.system;
    let t = &plan.template;
    let n = system.n_unknowns();
    if n > MAX_UNKNOWNS {
        return Err(format!(
            "{n} unknowns exceed the template capacity {MAX_UNKNOWNS}"
        ));
    }
    if system.equations.len() > MAX_EQUATIONS || t.columns().len() > MAX_COLUMNS {
        return Err(format!(
            "{} equations or {} template columns exceed the capacity {MAX_EQUATIONS} / {MAX_COLUMNS}",
            system.equations.len(),
            t.columns().len()
        ));
    }
    let n_coefficients: usize = system.equations.iter().map(|e| e.terms.len()).sum();
    if n_coefficients > MAX_COEFFICIENTS || t.reducible.len() * t.basis.len() > MAX_REDUCED {
        return Err(format!(
            "{n_coefficients} coefficients or {} reduced entries exceed the capacity {MAX_COEFFICIENTS} / {MAX_REDUCED}",
            t.reducible.len() * t.basis.len()
        ));
    }
    if t.basis.len() > MAX_ROOTS {
        return Err(format!(
            "{} solutions exceed the action-matrix capacity {MAX_ROOTS}",
            t.basis.len()
        ));
    }
    // Coefficients in a flat order: equation-major, terms in the order of the system.
    let coefficients: Vec<_> = system
        .equations
        .iter()
        .flat_map(|eq| eq.terms.iter().map(|(_, c)| c.clone()))
        .collect();
    let params: Vec<_> = meta
        .inputs
        .iter()
        .map(|i| crate::symbols::var(&i.name))
        .collect();
    // Generic over the support code's `Lane`: `f64` in the kernel, forward mode in its
    // linearisation.
    let mut names = Vec::new();
    let mut first = Vec::new();
    for (e, eq) in system.equations.iter().enumerate() {
        first.push((names.len(), eq.label.clone(), eq.terms.len()));
        names.extend((0..eq.terms.len()).map(|k| format!("c{e}_{k}")));
    }
    let mut outputs = Outputs::as_is(&coefficients, |i| names[i].clone());
    for (i, label) in first
        .into_iter()
        .map(|(i, label, n)| (i, format!("{label}: the coefficients of its {n} monomials")))
    {
        outputs.comment_at(i, label);
    }
    let emitted = emit_outputs(&outputs, &params, Numbers::Lanes)?;
    let columns = t.columns();
    let template_terms = plan.template_terms();
    let mut template_first = Vec::new();
    let mut n_template_coefficients = 0;
    for terms in &template_terms {
        template_first.push(n_template_coefficients);
        n_template_coefficients += terms.len();
    }
    if n_template_coefficients > MAX_COEFFICIENTS {
        return Err(format!(
            "{n_template_coefficients} template coefficients exceed the capacity {MAX_COEFFICIENTS}"
        ));
    }
    let mut fill = Vec::new();
    let mut fill_positions = Vec::new();
    for (r, (eq, shift)) in t.rows.iter().enumerate() {
        for (k, m) in template_terms[*eq].iter().enumerate() {
            // A monomial without a column is an excessive one that is not a pivot: exactly zero
            // after the elimination of the columns before it, so it is left out.
            if let Some(col) = columns.iter().position(|x| *x == times(m, shift)) {
                fill_positions.push((r, col, template_first[*eq] + k));
                let (r, col, k) = (index(r), index(col), index(template_first[*eq] + k));
                fill.push(quote!((#r, #col, #k)));
            }
        }
    }
    let mut eliminations = Vec::new();
    for order in [&plan.order, &plan.alternative] {
        let (at, compact) = compact_fill(order, &fill_positions)?;
        eliminations.push(elimination_body(plan, order, &at, &compact)?);
    }
    let (elimination, alternative) = (&eliminations[0], &eliminations[1]);
    let residuals = residuals_body(system);
    let relative = relative_residual_body(system);
    let template_unknowns = plan.template_unknowns();
    let nt = template_unknowns.len();
    // Per action unknown i: x_i · basis j in the basis (the multiplication matrix of x_i).
    let multiplication = t
        .actions
        .iter()
        .flat_map(|&i| {
            let unit: Monomial = (0..nt).map(|j| u32::from(j == i)).collect();
            t.basis.iter().map(move |b| times(&unit, b))
        })
        .map(|m| reduced(&m, plan))
        .collect::<Result<Vec<_>, _>>()?;
    let readout = (0..nt)
        .map(|k| reduced(&(0..nt).map(|j| u32::from(j == k)).collect(), plan))
        .collect::<Result<Vec<_>, _>>()?;
    let kinds = system.unknowns.iter().map(|u| {
        if u == crate::symbols::LAMBDA {
            quote!(UnknownKind::Lambda)
        } else if crate::principal::is_principal(u) {
            quote!(UnknownKind::Stiffness)
        } else {
            quote!(UnknownKind::Length)
        }
    });
    let pick = |f: &dyn Fn(&str) -> bool| -> Vec<proc_macro2::Literal> {
        meta.inputs
            .iter()
            .enumerate()
            .filter(|(_, i)| f(&i.name))
            .map(|(k, _)| index(k))
            .collect()
    };
    let scaled_body = scaled_body(system);
    let scaled_ident = ident(&format!("{}_scaled", meta.name));
    let lengths = pick(&|n| meta.fixed.iter().any(|f| f == n));
    let stiffness = pick(&|n| n.starts_with('k') && !n.ends_with("_g2m"));
    let inertia = pick(&|n| n.starts_with('i'));
    let action_names = t
        .actions
        .iter()
        .map(|&i| system.unknowns[template_unknowns[i]].as_str());
    let reduction = reduction_tokens(plan, meta.name);
    let (reduction_fn, reduction_entry) = (reduction.function, reduction.entry);
    let conics = conics_tokens(plan, meta.name, &template_terms, &template_first)?;
    let (conics_fn, conics_entry) = (conics.function, conics.entry);
    let np = index(meta.inputs.len());
    let nc = index(coefficients.len());
    let fn_ident = ident(meta.name);
    let coeff_ident = ident(&format!("{}_coefficients", meta.name));
    let pivoted_ident = ident(&format!("{}_pivoted", meta.name));
    let tables_ident = ident(&format!("{}_TABLES", meta.name.to_uppercase()));
    let batch_ident = ident(&format!("{}_batch", meta.name));
    let batch_on_ident = ident(&format!("{}_batch_on", meta.name));
    let lanes_ident = ident(&format!("{}Lanes", camel(meta.name)));
    let elim_ident = ident(&format!("{}_eliminate", meta.name));
    let alternative_ident = ident(&format!("{}_eliminate_alternative", meta.name));
    let residuals_ident = ident(&format!("{}_residuals", meta.name));
    let relative_ident = ident(&format!("{}_relative_residual", meta.name));
    let jacobian_ident = ident(&super::sensitivity::jacobian_name(meta.name));
    let statements = emitted.statements;
    let (n_eq, n_rows, n_cols, n_elim, n_red) = (
        index(system.equations.len()),
        index(t.rows.len()),
        index(columns.len()),
        index(t.n_elim()),
        index(t.reducible.len()),
    );
    let mut doc = TokenStream::new();
    for (i, l) in meta.doc.iter().enumerate() {
        if i > 0 {
            doc.extend(quote!(#[doc = ""]));
        }
        let l = format!(" {l}");
        doc.extend(quote!(#[doc = #l]));
    }
    let tokens = quote! {
        #doc
        pub fn #fn_ident(inputs: &[f64]) -> Result<TemplateSolution, KernelError> {
            let p = check_inputs::<#np>(inputs)?;
            let raw = #coeff_ident(&p);
            Ok(solve_template(&#tables_ident, &p, &raw, false))
        }

        fn #pivoted_ident(inputs: &[f64]) -> Result<TemplateSolution, KernelError> {
            let p = check_inputs::<#np>(inputs)?;
            let raw = #coeff_ident(&p);
            Ok(solve_template(&#tables_ident, &p, &raw, true))
        }

        fn #batch_ident(
            columns: &[&[f64]],
            out: &mut [TemplateBatchResult],
        ) -> Result<(), KernelError> {
            dispatch_template_batch::<#np, #nc, #lanes_ident>(columns, out, InstructionSet::best())
        }

        fn #batch_on_ident(
            columns: &[&[f64]],
            out: &mut [TemplateBatchResult],
            isa: InstructionSet,
        ) -> Result<(), KernelError> {
            dispatch_template_batch::<#np, #nc, #lanes_ident>(columns, out, isa)
        }

        struct #lanes_ident;

        impl TemplateLanes<#np, #nc> for #lanes_ident {
            #[inline(always)]
            fn coefficients<V: Lane>(p: &[V; #np]) -> [V; #nc] {
                #coeff_ident(p)
            }

            fn tables() -> &'static TemplateTables {
                &#tables_ident
            }
        }

        // Inlined into the batched driver, so that a block's coefficients are compiled with
        // its instruction set.
        #[inline(always)]
        fn #coeff_ident<V: Lane>(p: &[V; #np]) -> [V; #nc] {
            #statements
            o
        }

        fn #jacobian_ident(
            inputs: &[f64],
            solved: &[f64],
            lambda: f64,
        ) -> Result<EquationJacobian, JacobianError> {
            template_jacobian(inputs, solved, lambda, #n_eq, #coeff_ident::<Dual>, #residuals_ident)
        }

        /// The elimination in the pivot order fixed at gen time: the reducible monomials in the
        /// basis into `tr`, and the smallest pivot ratio (`Err` when a pivot is too small).
        fn #elim_ident(
            c: &[f64; MAX_TEMPLATE_COEFFICIENTS],
            tr: &mut [f64; MAX_TEMPLATE_REDUCED],
        ) -> Result<f64, f64> {
            #elimination
        }

        /// The same in the alternative order, for a design whose pivot in the first is too small.
        fn #alternative_ident(
            c: &[f64; MAX_TEMPLATE_COEFFICIENTS],
            tr: &mut [f64; MAX_TEMPLATE_REDUCED],
        ) -> Result<f64, f64> {
            #alternative
        }

        fn #residuals_ident(
            c: &[f64; MAX_TEMPLATE_COEFFICIENTS],
            u: &[f64; MAX_TEMPLATE_UNKNOWNS],
        ) -> ([f64; MAX_TEMPLATE_EQUATIONS], TemplateJacobian) {
            #residuals
        }

        fn #relative_ident(
            c: &[f64; MAX_TEMPLATE_COEFFICIENTS],
            u: &[f64; MAX_TEMPLATE_UNKNOWNS],
        ) -> f64 {
            #relative
        }

        #reduction_fn

        #conics_fn

        /// The coefficients in the non-dimensional unknowns (`s`: the unknowns' scales), each
        /// equation normalised by its largest; `None` if an equation's terms all vanish.
        fn #scaled_ident(
            raw: &[f64],
            s: &[f64; MAX_TEMPLATE_UNKNOWNS],
        ) -> Option<[f64; MAX_TEMPLATE_COEFFICIENTS]> {
            #scaled_body
        }

        static #tables_ident: TemplateTables = TemplateTables {
            unknowns: &[#(#kinds),*],
            n_equations: #n_eq,
            n_rows: #n_rows,
            n_cols: #n_cols,
            n_elim: #n_elim,
            n_reducible: #n_red,
            fill: &[#(#fill),*],
            eliminate: [#elim_ident, #alternative_ident],
            scaled: #scaled_ident,
            residuals: #residuals_ident,
            relative_residual: #relative_ident,
            multiplication: &[#(#multiplication),*],
            readout: &[#(#readout),*],
            reduction: #reduction_entry,
            conics: #conics_entry,
            length_inputs: &[#(#lengths),*],
            stiffness_inputs: &[#(#stiffness),*],
            inertia_inputs: &[#(#inertia),*],
        };
    };
    let name = meta.name;
    let problem = ident(meta.problem);
    let n_mounts = index(meta.n_mounts);
    let general = meta.general_plane;
    let fixed = meta.fixed;
    let solved = meta.solved;
    let inputs: Vec<&String> = meta.inputs.iter().map(|i| &i.name).collect();
    let input_kinds = super::meta::kinds_tokens(meta.inputs)?;
    let solutions = index(plan.solutions());
    let registry_entry = quote! {
        TemplateInfo {
            name: #name,
            problem: Problem::#problem,
            n_mounts: #n_mounts,
            general_plane: #general,
            fixed: &[#(#fixed),*],
            solved: &[#(#solved),*],
            inputs: &[#(#inputs),*],
            input_kinds: &[#(#input_kinds),*],
            solutions: #solutions,
            template_size: (#n_rows, #n_cols),
            actions: &[#(#action_names),*],
            eval: #fn_ident,
            eval_pivoted: #pivoted_ident,
            eval_batch: #batch_ident,
            eval_batch_on: #batch_on_ident,
        }
    };
    Ok(TemplateKernel {
        tokens,
        registry_entry,
        n_inputs: meta.inputs.len(),
    })
}

/// `snake_case` as `CamelCase`, for a type's name.
fn camel(name: &str) -> String {
    name.split('_')
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
                .unwrap_or_default()
        })
        .collect()
}

/// One equation's coefficients `array[range]` divided by their largest magnitude; `None` from
/// the kernel when that is zero or not finite.
fn normalised(array: &TokenStream, range: std::ops::Range<usize>) -> TokenStream {
    let entries: Vec<_> = range.map(index).collect();
    quote! {
        let norm = 0.0_f64 #(.max(#array[#entries].abs()))*;
        if norm == 0.0 || !norm.is_finite() {
            return None;
        }
        #(#array[#entries] /= norm;)*
    }
}

/// `c[k] = raw[k]` times its monomial of the scales, then per equation the largest |c| and the
/// division by it (the order of the operations of a loop over the exponent tables).
fn scaled_body(system: &crate::template::system::PolySystem) -> TokenStream {
    let mut lines = Vec::new();
    let mut k = 0usize;
    for eq in &system.equations {
        let first = k;
        for (m, _) in &eq.terms {
            let factors: Vec<TokenStream> = m
                .iter()
                .enumerate()
                .flat_map(|(i, &e)| {
                    let i = index(i);
                    (0..e).map(move |_| quote!(s[#i]))
                })
                .collect();
            let ki = index(k);
            lines.push(match factors.split_first() {
                None => quote!(c[#ki] = raw[#ki];),
                Some((first, rest)) => quote!(c[#ki] = raw[#ki] * (#first #(* #rest)*);),
            });
            k += 1;
        }
        lines.push(normalised(&quote!(c), first..k));
    }
    quote! {
        let mut c = [0.0_f64; MAX_TEMPLATE_COEFFICIENTS];
        #(#lines)*
        Some(c)
    }
}

/// The linear elimination's code: the reduced coefficients as straight-line code and the
/// `TemplateReduction` entry of the tables (`None` for a template on the selection's own
/// equations).
struct ReductionTokens {
    function: TokenStream,
    entry: TokenStream,
}

fn reduction_tokens(plan: &TemplatePlan, name: &str) -> ReductionTokens {
    let Some(r) = &plan.reduction else {
        return ReductionTokens {
            function: TokenStream::new(),
            entry: quote!(None),
        };
    };
    let mut lines = Vec::new();
    let mut j = 0usize;
    for terms in &r.equations {
        let first = j;
        for (_, products) in terms {
            let sum = products.iter().map(|p| {
                let k = index(p.coefficient);
                let factors = p.factors.iter().map(|&(i, pos)| {
                    let (i, pos) = (index(i), index(pos));
                    quote!(a[#i][#pos])
                });
                quote!(c[#k] #(* #factors)*)
            });
            let ji = index(j);
            lines.push(quote!(r[#ji] = #(#sum)+*;));
            j += 1;
        }
        lines.push(normalised(&quote!(r), first..j));
    }
    let reduce_ident = ident(&format!("{name}_reduce"));
    let kept = r.kept.iter().map(|&i| index(i));
    let eliminated = r.eliminated.iter().map(|&i| index(i));
    // Each linear equation's terms (distinct monomials of degree ≤ 1) at their columns.
    let e = r.eliminated.len();
    let mut column_of = vec![0usize; plan.system.n_unknowns() + 1];
    for (i, &u) in r.eliminated.iter().enumerate() {
        column_of[u] = i;
    }
    for (j, &u) in r.kept.iter().enumerate() {
        column_of[u] = e + 1 + j;
    }
    let mut k = 0usize;
    let mut linear_fill = Vec::new();
    for (eq, equation) in plan.system.equations.iter().enumerate() {
        for (m, _) in &equation.terms {
            if let Some(row) = r.linear.iter().position(|&l| l == eq) {
                let col = m.iter().position(|&x| x == 1).map_or(e, |u| column_of[u]);
                let (row, col, ki) = (index(row), index(col), index(k));
                linear_fill.push(quote!((#row, #col, #ki)));
            }
            k += 1;
        }
    }
    ReductionTokens {
        function: quote! {
            /// The template's coefficients: the other equations' terms with every eliminated
            /// unknown replaced by its affine form in the kept ones (`a`), each equation
            /// normalised by its largest; `None` if one vanishes.
            fn #reduce_ident(
                c: &[f64; MAX_TEMPLATE_COEFFICIENTS],
                a: &AffineForms,
            ) -> Option<[f64; MAX_TEMPLATE_COEFFICIENTS]> {
                let mut r = [0.0_f64; MAX_TEMPLATE_COEFFICIENTS];
                #(#lines)*
                Some(r)
            }
        },
        entry: quote! {
            Some(TemplateReduction {
                kept: &[#(#kept),*],
                eliminated: &[#(#eliminated),*],
                linear_fill: &[#(#linear_fill),*],
                reduce: #reduce_ident,
            })
        },
    }
}

/// The conic fast path's code: the template's coefficients gathered into the rows
/// [1, x, y, λ, x², x y, y²] of its three equations (straight-line, generic over `Lane`; the
/// terms in products of λ are left out, their coefficients vanish) and the `TemplateConics`
/// entry of the tables (`None` for a kernel without the conic form).
fn conics_tokens(
    plan: &TemplatePlan,
    name: &str,
    template_terms: &[Vec<Monomial>],
    template_first: &[usize],
) -> Result<ReductionTokens, String> {
    use crate::template::conics::{SLOTS, Slot};
    let Some(conics) = &plan.conics else {
        return Ok(ReductionTokens {
            function: TokenStream::new(),
            entry: quote!(None),
        });
    };
    let (mut rows, mut n_filled) = (Vec::new(), 0usize);
    for (terms, &first) in template_terms.iter().zip(template_first) {
        let mut slots: Vec<TokenStream> = vec![quote!(zero); SLOTS];
        for (k, m) in terms.iter().enumerate() {
            match conics.slot(m) {
                Some(Slot::At(slot)) => {
                    let k = index(first + k);
                    slots[slot] = quote!(ct[#k]);
                    n_filled += 1;
                }
                Some(Slot::Vanishes) => {}
                None => return Err(format!("{name}: monomial {m:?} has no conic slot")),
            }
        }
        rows.push(quote!([#(#slots),*]));
    }
    // A slot no equation fills (none in the shipped kernels) reads a zero of the lane type.
    let zero = (n_filled < SLOTS * template_terms.len()).then(|| quote!(let zero = V::splat(0.0);));
    let rows_ident = ident(&format!("{name}_conic_rows"));
    let (x, y, w) = (index(conics.x), index(conics.y), index(conics.w));
    Ok(ReductionTokens {
        function: quote! {
            /// The template's three equations as rows [1, x, y, λ, x², x y, y²].
            fn #rows_ident<V: Lane>(ct: &[V; MAX_TEMPLATE_COEFFICIENTS]) -> ConicRows<V> {
                #zero
                [#(#rows),*]
            }
        },
        entry: quote! {
            Some(TemplateConics {
                rows: #rows_ident::<f64>,
                x: #x,
                y: #y,
                w: #w,
            })
        },
    })
}

/// The position of each (row, column) of the template in the compact storage.
type Slots = BTreeMap<(usize, usize), usize>;

/// The compact storage of the fixed-order elimination: every (row, column) it reads or writes,
/// row-major, and the position of each in that array.
fn slots(order: &FixedOrder, fill: &[(usize, usize, usize)]) -> Slots {
    let mut touched: BTreeSet<(usize, usize)> = fill.iter().map(|&(r, c, _)| (r, c)).collect();
    for (k, step) in order.steps.iter().enumerate() {
        for &r in &step.targets {
            for &j in &step.updates {
                touched.insert((r, j));
            }
            touched.insert((r, k));
        }
    }
    touched
        .into_iter()
        .enumerate()
        .map(|(i, p)| (p, i))
        .collect()
}

/// The fill into the compact array of `order`'s elimination (slot, coefficient index) and the
/// slot of every touched (row, column).
fn compact_fill(
    order: &FixedOrder,
    fill: &[(usize, usize, usize)],
) -> Result<(Slots, Vec<(usize, usize)>), String> {
    let at = slots(order, fill);
    let fill = fill
        .iter()
        .map(|&(r, c, k)| {
            at.get(&(r, c))
                .map(|&s| (s, k))
                .ok_or_else(|| format!("template entry ({r}, {c}) has no slot"))
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok((at, fill))
}
