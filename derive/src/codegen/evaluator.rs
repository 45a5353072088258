//! Straight-line f64 code for a list of expressions, from Symbolica's optimised evaluator
//! (Horner schemes and common-subexpression elimination), exported as its portable instruction
//! stream and written out as single-assignment Rust: each input read once from `p` into a
//! binding of its name, each value the stream computes a fresh `let` (a register slot the
//! stream reuses gets a new name at every write), and the outputs assembled into `o` at the end,
//! each under the name and comment its emitter gave it ([`Outputs`]).

use std::collections::{BTreeSet, HashMap};

use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;
use symbolica::evaluate::Slot;
use symbolica::prelude::*;

use super::meta::ident;
use super::terms::Outputs;

/// The statements computing `o` (`let o = [..; outputs]`) from `p`.
pub struct Emitted {
    pub statements: TokenStream,
    pub outputs: usize,
}

/// What the emitted code computes with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Numbers {
    /// Plain `f64`.
    F64,
    /// The support code's lane type `V: Lane` (one design or a block of designs).
    Lanes,
}

impl Numbers {
    /// The constant `v` in this arithmetic.
    pub fn constant(self, v: f64) -> TokenStream {
        match self {
            Numbers::F64 => float(v),
            Numbers::Lanes => {
                let lit = Literal::f64_unsuffixed(v.abs());
                if v.is_sign_negative() {
                    quote!(V::splat(-#lit))
                } else {
                    quote!(V::splat(#lit))
                }
            }
        }
    }
}

/// A float literal, negative values parenthesised so that they can stand anywhere.
pub fn float(v: f64) -> TokenStream {
    let lit = Literal::f64_unsuffixed(v.abs());
    if v.is_sign_negative() {
        quote!((-#lit))
    } else {
        quote!(#lit)
    }
}

/// `items` joined by `op`, e.g. `a * b * c`.
pub fn join(items: &[TokenStream], op: TokenStream) -> TokenStream {
    let mut out = TokenStream::new();
    for (k, item) in items.iter().enumerate() {
        if k > 0 {
            out.extend(op.clone());
        }
        out.extend(item.clone());
    }
    out
}

pub fn index(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

fn is_minus_one(s: &Slot, constants: &[f64]) -> bool {
    matches!(s, Slot::Const(i) if constants.get(*i) == Some(&-1.0))
}

/// A slot of the instruction stream, as a key for the value it holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Register {
    Temp(usize),
    Out(usize),
}

fn register(s: &Slot) -> Option<Register> {
    match s {
        Slot::Temp(i) => Some(Register::Temp(*i)),
        Slot::Out(i) => Some(Register::Out(*i)),
        _ => None,
    }
}

/// The names of the stream's values: inputs by their own names, the last value written to
/// output i by the output's name, every other value `t<k>` in the order of the stream.
struct Bindings<'a> {
    constants: &'a [f64],
    numbers: Numbers,
    inputs: Vec<Ident>,
    used_inputs: BTreeSet<usize>,
    current: HashMap<Register, TokenStream>,
    temporaries: usize,
}

impl Bindings<'_> {
    /// The value in `s` now. A register read before any write holds zero, as the arrays the
    /// stream was written for start zeroed.
    fn read(&mut self, s: &Slot) -> Result<TokenStream, String> {
        Ok(match s {
            Slot::Param(i) => {
                let name = self
                    .inputs
                    .get(*i)
                    .ok_or("input slot out of range")?
                    .clone();
                self.used_inputs.insert(*i);
                quote!(#name)
            }
            Slot::Const(i) => self
                .numbers
                .constant(*self.constants.get(*i).ok_or("constant slot out of range")?),
            other => {
                let r = register(other).ok_or("unknown slot")?;
                match self.current.get(&r) {
                    Some(v) => v.clone(),
                    None => self.numbers.constant(0.0),
                }
            }
        })
    }

    fn reads(&mut self, slots: &[&Slot]) -> Result<Vec<TokenStream>, String> {
        slots.iter().map(|s| self.read(s)).collect()
    }

    fn temporary(&mut self) -> Ident {
        self.temporaries += 1;
        ident(&format!("t{}", self.temporaries - 1))
    }
}

/// A valid identifier for an input name (`kyy_m1` stays `kyy_m1`).
fn input_ident(name: &str) -> Ident {
    let mut s: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if s.chars().next().is_none_or(|c| c.is_ascii_digit()) {
        s.insert_str(0, "in_");
    }
    ident(&s)
}

/// Emits `f64` code for `exprs` as functions of `params` (in that order, read from `p`).
pub fn emit(exprs: &[Atom], params: &[Atom]) -> Result<Emitted, String> {
    emit_in(exprs, params, Numbers::F64)
}

/// As [`emit`], in the arithmetic `numbers`; the outputs are named `o<i>`.
pub fn emit_in(exprs: &[Atom], params: &[Atom], numbers: Numbers) -> Result<Emitted, String> {
    emit_outputs(&Outputs::unnamed(exprs), params, numbers)
}

/// As [`emit_in`] for the named and commented outputs `out`.
pub fn emit_outputs(out: &Outputs, params: &[Atom], numbers: Numbers) -> Result<Emitted, String> {
    let exprs = out.exprs();
    let evaluator = Atom::evaluator_multiple(exprs, params)
        .optimization_settings(OptimizationSettings::default().cores(1))
        .build()
        .map_err(|e| format!("evaluator: {e}"))?;
    let evaluator = evaluator.map_coeff(&|x| x.re.to_f64());
    let exported = evaluator.export_instructions();
    if !exported.sub_evaluators.is_empty() {
        return Err("unexpected sub-evaluators".into());
    }
    let inputs: Vec<Ident> = params
        .iter()
        .map(|p| {
            p.get_symbol()
                .map(|s| input_ident(s.get_stripped_name()))
                .ok_or("an input is not a symbol")
        })
        .collect::<Result<_, _>>()?;
    let output_names: Vec<Ident> = out.names().iter().map(|n| ident(n)).collect();
    let mut taken = BTreeSet::new();
    for name in inputs.iter().chain(&output_names) {
        let name = name.to_string();
        let generated = name
            .strip_prefix('t')
            .is_some_and(|k| k.parse::<usize>().is_ok());
        if generated || name == "p" || name == "o" || !taken.insert(name.clone()) {
            return Err(format!("binding name `{name}` is not unique"));
        }
    }
    // The last write to each output slot binds the output's name.
    let mut last_write = HashMap::new();
    for (k, instruction) in exported.instructions.iter().enumerate() {
        let target = match instruction {
            Instruction::Add(o, ..)
            | Instruction::Mul(o, ..)
            | Instruction::Pow(o, ..)
            | Instruction::Assign(o, _) => o,
            other => return Err(format!("unsupported instruction {other}")),
        };
        if let Slot::Out(i) = target {
            last_write.insert(*i, k);
        }
    }
    let mut b = Bindings {
        constants: &exported.constants,
        numbers,
        inputs,
        used_inputs: BTreeSet::new(),
        current: HashMap::new(),
        temporaries: 0,
    };
    let mut statements = TokenStream::new();
    for (k, instruction) in exported.instructions.iter().enumerate() {
        let (target, value) = match instruction {
            Instruction::Add(out, args, _) => {
                let args = b.reads(&args.iter().collect::<Vec<_>>())?;
                (out, join(&args, quote!(+)))
            }
            Instruction::Mul(out, args, _) => {
                // A factor −1 is a negation, not a multiplication.
                let c = b.constants;
                let negate = args.iter().any(|a| is_minus_one(a, c));
                let factors: Vec<&Slot> = args.iter().filter(|a| !is_minus_one(a, c)).collect();
                let factors = b.reads(&factors)?;
                let product = join(&factors, quote!(*));
                let value = match (negate, factors.len()) {
                    (false, _) => product,
                    (true, 1) => quote!(-#product),
                    (true, _) => quote!(-(#product)),
                };
                (out, value)
            }
            Instruction::Pow(out, base, e, _) => {
                let base = b.read(base)?;
                let one = numbers.constant(1.0);
                let value = match *e {
                    -1 => quote!(#one / #base),
                    2 => quote!(#base * #base),
                    -2 => quote!(#one / (#base * #base)),
                    e if e > 2 => {
                        let factors: Vec<TokenStream> =
                            std::iter::repeat_n(base, e.unsigned_abs() as usize).collect();
                        join(&factors, quote!(*))
                    }
                    e => return Err(format!("unsupported power {e}")),
                };
                (out, value)
            }
            Instruction::Assign(out, v) => {
                // A copy binds no new value: the slot holds what `v` holds.
                let v = b.read(v)?;
                let r = register(out).ok_or("assignment to an input or constant")?;
                b.current.insert(r, v);
                continue;
            }
            other => return Err(format!("unsupported instruction {other}")),
        };
        let name = match target {
            Slot::Out(i) if last_write.get(i) == Some(&k) => output_names
                .get(*i)
                .ok_or("output slot out of range")?
                .clone(),
            _ => b.temporary(),
        };
        statements.extend(quote!(let #name = #value;));
        let r = register(target).ok_or("write to an input or constant")?;
        b.current.insert(r, quote!(#name));
    }
    let outputs = exported.output_count;
    if outputs != exprs.len() {
        return Err(format!("{outputs} outputs for {} expressions", exprs.len()));
    }
    let values = (0..outputs)
        .map(|i| b.read(&Slot::Out(i)))
        .collect::<Result<Vec<_>, _>>()?;
    let mut body = TokenStream::new();
    for &i in &b.used_inputs {
        let (name, i) = (&b.inputs[i], index(i));
        body.extend(quote!(let #name = p[#i];));
    }
    body.extend(statements);
    body.extend(super::comments::marker(&out.comments()));
    body.extend(quote!(let o = [#(#values),*];));
    Ok(Emitted {
        statements: body,
        outputs,
    })
}
