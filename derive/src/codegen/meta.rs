//! What every generated kernel shares: its inputs with units, its documentation, its typed and
//! flat entry points and its registry entry.

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use rollaxis_kernel_support::KernelInput;
use rollaxis_kernel_support::input::{Axis, MountSet};

use super::evaluator::index;
use super::ops::Ops;

/// One kernel input: its registry name, what it is (for the closed-form, least-squares and
/// template kernels) and its SI unit.
#[derive(Debug, Clone)]
pub struct Input {
    pub name: String,
    pub kind: Option<KernelInput>,
    /// Readable SI unit (`N/m`, `kg·m²`, …).
    pub unit: &'static str,
}

impl Input {
    /// The input `name` that is `kind`, in the descriptor's unit.
    pub fn of_kind(name: String, kind: KernelInput) -> Input {
        Input {
            name,
            kind: Some(kind),
            unit: kind.unit(),
        }
    }

    /// A value no descriptor covers (the unknowns of (30a–c) the alignment kernels'
    /// linearisation takes after their inputs), in `unit`.
    pub fn other(name: String, unit: &'static str) -> Input {
        Input {
            name,
            kind: None,
            unit,
        }
    }

    pub fn readable_unit(&self) -> &'static str {
        self.unit
    }

    /// The typed field: the name with its unit as a suffix (`kyy_m1_n_per_m`).
    pub fn field(&self) -> Ident {
        let suffix = match self.unit {
            "N/m" => "n_per_m",
            "kg·m²" => "kg_m2",
            "N" => "n",
            "N·m" => "n_m",
            other => other,
        };
        ident(&format!("{}_{suffix}", self.name))
    }

    /// The descriptor as a `KernelInput` literal of the generated registry.
    pub fn kind_tokens(&self) -> Result<TokenStream, String> {
        let kind = self
            .kind
            .ok_or_else(|| format!("kernel input `{}` has no descriptor", self.name))?;
        let axis = |a: Axis| {
            let v = ident(&format!("{a:?}"));
            quote!(input::Axis::#v)
        };
        let set = |s: MountSet| {
            let v = ident(&format!("{s:?}"));
            quote!(input::MountSet::#v)
        };
        Ok(match kind {
            KernelInput::Stiffness {
                set: s,
                mount,
                row,
                col,
            } => {
                let (s, m, r, c) = (set(s), index(mount), axis(row), axis(col));
                quote!(KernelInput::Stiffness { set: #s, mount: #m, row: #r, col: #c })
            }
            KernelInput::Position {
                set: s,
                mount,
                axis: a,
            } => {
                let (s, m, a) = (set(s), index(mount), axis(a));
                quote!(KernelInput::Position { set: #s, mount: #m, axis: #a })
            }
            KernelInput::MetresPerGamma {
                set: s,
                mount,
                axis: a,
            } => {
                let (s, m, a) = (set(s), index(mount), axis(a));
                quote!(KernelInput::MetresPerGamma { set: #s, mount: #m, axis: #a })
            }
            KernelInput::Inertia { body, entry } => {
                let b = ident(&format!("{body:?}"));
                let e = ident(&format!("{entry:?}"));
                quote!(KernelInput::Inertia { body: input::Body::#b, entry: input::InertiaEntry::#e })
            }
            KernelInput::InertialInertia { body, entry } => {
                let b = ident(&format!("{body:?}"));
                let e = ident(&format!("{entry:?}"));
                quote!(KernelInput::InertialInertia {
                    body: input::Body::#b, entry: input::InertiaEntry::#e
                })
            }
            KernelInput::KnownColumn { row } => {
                let r = index(row);
                quote!(KernelInput::KnownColumn { row: #r })
            }
            KernelInput::Offset { axis: a } => {
                let a = axis(a);
                quote!(KernelInput::Offset { axis: #a })
            }
            KernelInput::PrincipalStiffness {
                set: s,
                mount,
                axis: a,
            } => {
                let (s, m, a) = (set(s), index(mount), axis(a));
                quote!(KernelInput::PrincipalStiffness { set: #s, mount: #m, axis: #a })
            }
            KernelInput::PrincipalDirection {
                set: s,
                mount,
                row,
                col,
                principal,
            } => {
                let (s, m, r, c, p) = (set(s), index(mount), axis(row), axis(col), axis(principal));
                quote!(KernelInput::PrincipalDirection {
                    set: #s, mount: #m, row: #r, col: #c, principal: #p
                })
            }
        })
    }
}

/// The `input_kinds` of a registry entry.
pub fn kinds_tokens(inputs: &[Input]) -> Result<Vec<TokenStream>, String> {
    inputs.iter().map(Input::kind_tokens).collect()
}

pub fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

fn camel(name: &str) -> String {
    name.split('_')
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map_or(String::new(), |f| f.to_uppercase().chain(c).collect())
        })
        .collect()
}

/// Everything the registry and the documentation say about a kernel.
#[derive(Debug, Clone)]
pub struct KernelMeta {
    pub name: String,
    /// `Problem::…` variant name.
    pub problem: &'static str,
    pub equations: String,
    pub n_mounts: usize,
    pub fixed: Vec<String>,
    pub solved: Vec<String>,
    pub inputs: Vec<Input>,
    pub ops: Ops,
    /// A readable breakdown of `ops` by stage.
    pub ops_breakdown: String,
    pub rank: usize,
    pub nullity: usize,
    pub has_null_space: bool,
    /// The size of the exact-condition kernel's LU (`lu_factor_<n>`), `None` for a
    /// least-squares kernel.
    pub lu: Option<usize>,
    /// The sizes (n, right-hand sides) of the least-squares kernel's pivoted solves
    /// (`pivoted_solve_<n>_<m>`).
    pub pivoted_solves: Vec<(usize, usize)>,
    /// Free-form paragraphs for the doc comment (first one is the summary line).
    pub doc: Vec<String>,
}

fn doc_attrs(lines: &[String]) -> TokenStream {
    let mut out = TokenStream::new();
    for (i, l) in lines.iter().enumerate() {
        if i > 0 {
            out.extend(quote!(#[doc = ""]));
        }
        let l = format!(" {l}");
        out.extend(quote!(#[doc = #l]));
    }
    out
}

impl KernelMeta {
    pub fn core_ident(&self) -> Ident {
        ident(&format!("{}_core", self.name))
    }

    pub fn flat_ident(&self) -> Ident {
        ident(&format!("{}_flat", self.name))
    }

    pub fn null_space_ident(&self) -> Ident {
        ident(&format!("{}_null_space", self.name))
    }

    pub fn lanes_ident(&self) -> Ident {
        ident(&format!("{}_lanes", self.name))
    }

    pub fn batch_flat_ident(&self) -> Ident {
        ident(&format!("{}_batch_flat", self.name))
    }

    pub fn batch_on_ident(&self) -> Ident {
        ident(&format!("{}_batch_on", self.name))
    }

    /// The batch input struct, the typed and flat batched entry points around `<name>_lanes`
    /// (every kernel of this kind is lane-generic).
    fn batch_entry_points(&self) -> TokenStream {
        let np = index(self.inputs.len());
        let n = index(self.solved.len());
        let struct_ident = ident(&format!("{}Batch", camel(&self.name)));
        let fn_ident = ident(&format!("{}_batch", self.name));
        let flat = self.batch_flat_ident();
        let on = self.batch_on_ident();
        let lanes = self.lanes_ident();
        let lanes_struct = ident(&format!("{}Lanes", camel(&self.name)));
        let fields: Vec<Ident> = self.inputs.iter().map(Input::field).collect();
        let field_docs: Vec<String> = self
            .inputs
            .iter()
            .map(|i| format!(" `{}` in {}, one per design.", i.name, i.readable_unit()))
            .collect();
        let struct_doc = format!(
            " Inputs of [`{}`] for many designs, one slice per input (all the same length), SI units.",
            fn_ident
        );
        let doc = format!(
            " [`{}`] for many designs per call (structure of arrays): `out.status.len()` \
             designs, outputs laid out as documented on [`BatchOutput`]. Bitwise the results of \
             the scalar kernel, in blocks of designs on the widest instruction set of this CPU \
             ([`InstructionSet::best`]).",
            self.name
        );
        let flat_doc =
            format!(" [`{fn_ident}`] over input columns in the order of `KernelInfo::inputs`.");
        let on_doc = format!(" [`{flat}`] on instruction set `isa`.");
        // A least-squares kernel's blocks reuse the previous block's first solve where its
        // system is bitwise the same (`ReducedSolve`); the exact-condition kernels reuse nothing.
        let reuse = match (self.problem, self.pivoted_solves.first()) {
            ("LeastSquares", Some(&(m, _))) => {
                let m = index(m);
                let block_lanes = ident(&format!("{}_block_lanes", self.name));
                quote! {
                    type Memo<B: Block> = Option<ReducedSolve<B, #m>>;
                    #[inline(always)]
                    fn block_lanes<B: Block>(
                        p: &[B; #np],
                        memo: &mut Self::Memo<B>,
                    ) -> AffineRoots<B, #n> {
                        #block_lanes(p, memo)
                    }
                }
            }
            _ => quote!(
                type Memo<B: Block> = ();
            ),
        };
        quote! {
            #[doc = #struct_doc]
            #[derive(Debug, Clone, Copy, PartialEq, Default)]
            pub struct #struct_ident<'a> {
                #( #[doc = #field_docs] pub #fields: &'a [f64], )*
            }

            impl<'a> #struct_ident<'a> {
                /// The input columns in the order of the flat entry point.
                pub fn columns(&self) -> [&'a [f64]; #np] {
                    [#(self.#fields),*]
                }
            }

            #[doc = #doc]
            pub fn #fn_ident(
                input: &#struct_ident<'_>,
                out: &mut BatchOutput<'_>,
            ) -> Result<(), KernelError> {
                #flat(&input.columns(), out)
            }

            #[doc = #flat_doc]
            pub fn #flat(columns: &[&[f64]], out: &mut BatchOutput<'_>) -> Result<(), KernelError> {
                #on(columns, out, InstructionSet::best())
            }

            #[doc = #on_doc]
            pub fn #on(
                columns: &[&[f64]],
                out: &mut BatchOutput<'_>,
                isa: InstructionSet,
            ) -> Result<(), KernelError> {
                dispatch_batch::<#np, #n, #lanes_struct>(columns, out, isa)
            }

            struct #lanes_struct;

            impl AffineLanes<#np, #n> for #lanes_struct {
                #[inline(always)]
                fn lanes<V: Lane>(p: &[V; #np]) -> AffineRoots<V, #n> {
                    #lanes(p)
                }
                #reuse
            }
        }
    }

    fn doc_lines(&self) -> Vec<String> {
        let mut lines = self.doc.clone();
        lines.push(format!("Fixed: {}.", self.fixed.join(", ")));
        lines.push(format!("Solved: {}, λ.", self.solved.join(", ")));
        let inputs: Vec<String> = self
            .inputs
            .iter()
            .map(|i| format!("{} [{}]", i.name, i.readable_unit()))
            .collect();
        lines.push(format!("Inputs in order: {}.", inputs.join(", ")));
        lines.push(format!(
            "Operation count: {} (additions {}, multiplications {}, divisions {}, square roots {}; negations not counted): {}.",
            self.ops.total(),
            self.ops.additions,
            self.ops.multiplications,
            self.ops.divisions,
            self.ops.square_roots,
            self.ops_breakdown
        ));
        lines
    }

    /// The typed input struct, the typed and flat entry points around `core`, and (optionally)
    /// the null-space entry point around `null_core`.
    pub fn entry_points(&self, core: TokenStream, null_core: Option<TokenStream>) -> TokenStream {
        let n = index(self.inputs.len());
        let struct_ident = ident(&format!("{}Input", camel(&self.name)));
        let fn_ident = ident(&self.name);
        let flat = self.flat_ident();
        let core_ident = self.core_ident();
        let fields: Vec<Ident> = self.inputs.iter().map(Input::field).collect();
        let field_docs: Vec<String> = self
            .inputs
            .iter()
            .map(|i| format!(" `{}` in {}.", i.name, i.readable_unit()))
            .collect();
        let doc = doc_attrs(&self.doc_lines());
        let struct_doc = format!(" Inputs of [`{}`], SI units.", self.name);
        let flat_doc = format!(
            " [`{}`] over a flat slice in the order of its `KernelInfo::inputs`.",
            self.name
        );
        let mut out = quote! {
            #[doc = #struct_doc]
            #[derive(Debug, Clone, Copy, PartialEq, Default)]
            pub struct #struct_ident {
                #( #[doc = #field_docs] pub #fields: f64, )*
            }

            impl #struct_ident {
                /// The inputs in the order of the flat entry point.
                pub fn to_array(self) -> [f64; #n] {
                    [#(self.#fields),*]
                }
            }

            #doc
            pub fn #fn_ident(input: &#struct_ident) -> Solution {
                #core_ident(&input.to_array())
            }

            #[doc = #flat_doc]
            pub fn #flat(inputs: &[f64]) -> Result<Solution, KernelError> {
                Ok(#core_ident(&check_inputs::<#n>(inputs)?))
            }

            #core
        };
        out.extend(self.batch_entry_points());
        if let Some(null_core) = null_core {
            let null_ident = self.null_space_ident();
            let null_doc = format!(
                " Null-space basis of the normal equations of [`{}`] in the solved locations.",
                self.name
            );
            out.extend(quote! {
                #[doc = #null_doc]
                pub fn #null_ident(
                    inputs: &[f64],
                    basis: &mut [[f64; MAX_SOLVED]; MAX_NULLITY],
                ) -> Result<bool, KernelError> {
                    let p = check_inputs::<#n>(inputs)?;
                    #null_core
                }
            });
        }
        out
    }

    /// The `KernelInfo` literal of this kernel.
    pub fn registry_entry(&self) -> Result<TokenStream, String> {
        let name = &self.name;
        let input_kinds = kinds_tokens(&self.inputs)?;
        let problem = ident(self.problem);
        let equations = &self.equations;
        let n_mounts = index(self.n_mounts);
        let fixed = &self.fixed;
        let solved = &self.solved;
        let inputs: Vec<&String> = self.inputs.iter().map(|i| &i.name).collect();
        let (a, m, d, s) = (
            index(self.ops.additions),
            index(self.ops.multiplications),
            index(self.ops.divisions),
            index(self.ops.square_roots),
        );
        let rank = index(self.rank);
        let nullity = index(self.nullity);
        let flat = self.flat_ident();
        let null_space = if self.has_null_space {
            let n = self.null_space_ident();
            quote!(Some(#n))
        } else {
            quote!(None)
        };
        let (eval_batch, eval_batch_on) = (self.batch_flat_ident(), self.batch_on_ident());
        Ok(quote! {
            KernelInfo {
                name: #name,
                problem: Problem::#problem,
                equations: #equations,
                n_mounts: #n_mounts,
                fixed: &[#(#fixed),*],
                solved: &[#(#solved),*],
                inputs: &[#(#inputs),*],
                input_kinds: &[#(#input_kinds),*],
                operation_count: OperationCount {
                    additions: #a,
                    multiplications: #m,
                    divisions: #d,
                    square_roots: #s,
                },
                rank: #rank,
                nullity: #nullity,
                eval: #flat,
                null_space: #null_space,
                eval_batch: #eval_batch,
                eval_batch_on: #eval_batch_on,
            }
        })
    }
}
