//! Template kernels: the coefficients of the selection's equations as optimised straight-line
//! code, and the static tables of its elimination template (the scatter of the coefficients into
//! the template, the action matrix and the read-out of the unknowns in the quotient basis). The
//! elimination, eigen-decomposition and Newton polish are the support code's `solve_template`.

use proc_macro2::TokenStream;
use quote::quote;

use super::evaluator::{emit, index};
use super::meta::{Input, ident};
use crate::template::TemplatePlan;
use crate::template::build::times;
use crate::template::fixed_order::FixedOrder;
use crate::template::system::Monomial;

/// Unknowns a template kernel may have (solved names and λ): `MAX_TEMPLATE_UNKNOWNS`.
const MAX_UNKNOWNS: usize = 8;

/// Equations and template columns the support code has room for: `MAX_TEMPLATE_EQUATIONS`,
/// `MAX_TEMPLATE_COLUMNS`.
const MAX_EQUATIONS: usize = 16;
const MAX_COLUMNS: usize = 256;

/// Solutions (the action matrix's size) the support code has room for: `MAX_TEMPLATE_ROOTS`.
const MAX_ROOTS: usize = 16;

/// A template kernel's tokens and registry entry.
pub struct TemplateKernel {
    pub tokens: TokenStream,
    pub registry_entry: TokenStream,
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
    if t.basis.len() > MAX_ROOTS {
        return Err(format!(
            "{} solutions exceed the action-matrix capacity {MAX_ROOTS}",
            t.basis.len()
        ));
    }
    // Coefficients in a flat order: equation-major, terms in the order of the system.
    let mut coefficients = Vec::new();
    let mut term_equation = Vec::new();
    let mut term_exponents = Vec::new();
    let mut first_term = Vec::new();
    for (e, eq) in system.equations.iter().enumerate() {
        first_term.push(coefficients.len());
        for (m, c) in &eq.terms {
            coefficients.push(c.clone());
            term_equation.push(index(e));
            let mut padded = [0u8; MAX_UNKNOWNS];
            for (slot, &x) in padded.iter_mut().zip(m) {
                *slot = u8::try_from(x).map_err(|_| "exponent too large")?;
            }
            let padded = padded.iter().map(|&x| index(usize::from(x)));
            term_exponents.push(quote!([#(#padded),*]));
        }
    }
    let params: Vec<_> = meta
        .inputs
        .iter()
        .map(|i| crate::symbols::var(&i.name))
        .collect();
    let emitted = emit(&coefficients, &params)?;
    let columns = t.columns();
    let mut fill = Vec::new();
    let mut fill_positions = Vec::new();
    for (r, (eq, shift)) in t.rows.iter().enumerate() {
        for (k, (m, _)) in system.equations[*eq].terms.iter().enumerate() {
            // A monomial without a column is an excessive one that is not a pivot: exactly zero
            // after the elimination of the columns before it, so it is left out.
            if let Some(col) = columns.iter().position(|x| *x == times(m, shift)) {
                fill_positions.push((r, col, first_term[*eq] + k));
                let (r, col, k) = (index(r), index(col), index(first_term[*eq] + k));
                fill.push(quote!((#r, #col, #k)));
            }
        }
    }
    let fixed = fixed_order_tables(plan, &fill_positions)?;
    // Per action unknown i: x_i · basis j in the basis (the multiplication matrix of x_i).
    let multiplication = t
        .actions
        .iter()
        .flat_map(|&i| {
            let unit: Monomial = (0..n).map(|j| u32::from(j == i)).collect();
            t.basis.iter().map(move |b| times(&unit, b))
        })
        .map(|m| reduced(&m, plan))
        .collect::<Result<Vec<_>, _>>()?;
    let readout = (0..n)
        .map(|k| reduced(&(0..n).map(|j| u32::from(j == k)).collect(), plan))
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
    let lengths = pick(&|n| meta.fixed.iter().any(|f| f == n));
    let stiffness = pick(&|n| n.starts_with('k') && !n.ends_with("_g2m"));
    let inertia = pick(&|n| n.starts_with('i'));
    let action_names = t.actions.iter().map(|&i| system.unknowns[i].as_str());
    let np = index(meta.inputs.len());
    let nc = index(coefficients.len());
    let fn_ident = ident(meta.name);
    let coeff_ident = ident(&format!("{}_coefficients", meta.name));
    let pivoted_ident = ident(&format!("{}_pivoted", meta.name));
    let tables_ident = ident(&format!("{}_TABLES", meta.name.to_uppercase()));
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

        fn #coeff_ident(p: &[f64; #np]) -> [f64; #nc] {
            #statements
            o
        }

        static #tables_ident: TemplateTables = TemplateTables {
            unknowns: &[#(#kinds),*],
            term_equation: &[#(#term_equation),*],
            term_exponents: &[#(#term_exponents),*],
            n_equations: #n_eq,
            n_rows: #n_rows,
            n_cols: #n_cols,
            n_elim: #n_elim,
            n_reducible: #n_red,
            fill: &[#(#fill),*],
            fixed: #fixed,
            multiplication: &[#(#multiplication),*],
            readout: &[#(#readout),*],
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
            solutions: #solutions,
            template_size: (#n_rows, #n_cols),
            actions: &[#(#action_names),*],
            eval: #fn_ident,
            eval_pivoted: #pivoted_ident,
        }
    };
    Ok(TemplateKernel {
        tokens,
        registry_entry,
    })
}

/// The compact storage of the fixed-order elimination: every (row, column) it reads or writes,
/// row-major, and the position of each in that array.
fn slots(
    order: &FixedOrder,
    fill: &[(usize, usize, usize)],
) -> std::collections::BTreeMap<(usize, usize), usize> {
    let mut touched: std::collections::BTreeSet<(usize, usize)> =
        fill.iter().map(|&(r, c, _)| (r, c)).collect();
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

/// The `FixedOrderTables` of a plan: the fill into the compact array, per step the pivot, the
/// rows' entries in the pivot column, the pivot row's entries at the updated columns and the
/// updated entries of every row (row after row), and the back substitution's entries.
fn fixed_order_tables(
    plan: &TemplatePlan,
    fill: &[(usize, usize, usize)],
) -> Result<TokenStream, String> {
    let t = &plan.template;
    let order = &plan.order;
    let at = slots(order, fill);
    if at.len() >= usize::from(u16::MAX) {
        return Err(format!(
            "{} positions exceed the fixed-order elimination's u16 indices",
            at.len()
        ));
    }
    let slot = |r: usize, c: usize| -> Result<proc_macro2::Literal, String> {
        at.get(&(r, c))
            .map(|&s| index(s))
            .ok_or_else(|| format!("template entry ({r}, {c}) has no slot"))
    };
    let fill_slots = fill
        .iter()
        .map(|&(r, c, k)| {
            let (s, k) = (slot(r, c)?, index(k));
            Ok(quote!((#s, #k)))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let (mut steps, mut rows, mut cols, mut dest) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (k, step) in order.steps.iter().enumerate() {
        let (r0, c0) = (rows.len(), cols.len());
        for &r in &step.targets {
            rows.push(slot(r, k)?);
            for &j in &step.updates {
                dest.push(slot(r, j)?);
            }
        }
        for &j in &step.updates {
            cols.push(slot(step.pivot, j)?);
        }
        let pivot = slot(step.pivot, k)?;
        let (r0, r1, c0, c1) = (index(r0), index(rows.len()), index(c0), index(cols.len()));
        steps.push(quote!(FixedStep { pivot: #pivot, rows: (#r0, #r1), cols: (#c0, #c1) }));
    }
    // Reducible i is the pivot row of column n_excessive + i: its entries from that column on.
    let n_excessive = t.excessive.len();
    let n_cols = t.columns().len();
    let mut back = Vec::new();
    for i in 0..t.reducible.len() {
        let row = order.steps[n_excessive + i].pivot;
        for c in n_excessive..n_cols {
            back.push(match at.get(&(row, c)) {
                Some(&s) => index(s),
                None => index(usize::from(u16::MAX)),
            });
        }
    }
    let n_slots = index(at.len());
    Ok(quote!(FixedOrderTables {
        n_slots: #n_slots,
        fill: &[#(#fill_slots),*],
        steps: &[#(#steps),*],
        rows: &[#(#rows),*],
        cols: &[#(#cols),*],
        dest: &[#(#dest),*],
        back: &[#(#back),*],
    }))
}
