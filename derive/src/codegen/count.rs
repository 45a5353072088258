//! Operation counts read off the emitted code: the tokens a kernel function is made of are
//! parsed with syn and every arithmetic operator, square root, select and comparison in them is
//! counted, so that the count in a kernel's documentation is that of the text it executes
//! (straight-line code: each operation in the text runs once per call).

use proc_macro2::TokenStream;
use quote::quote;
use syn::visit::Visit;
use syn::{BinOp, Expr, ExprBinary, ExprCall, ExprMethodCall};

use super::ops::{Decisions, Ops};

/// The arithmetic and the decisions of a piece of code.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    pub ops: Ops,
    pub decisions: Decisions,
}

/// The counts of `tokens`: statements, an expression or items (functions are counted with
/// their bodies). Binary `+ -` are additions, `*` multiplications, `/` divisions (their
/// compound assignments alike), `.sqrt()` a square root, `.mul_add(..)` a multiplication and
/// an addition; `V::select(..)` a select; `.gt(..)`, `.lt(..)`, `.ge(..)`, `.le(..)`,
/// `.is_finite()` and `< <= > >=` comparisons. Negations, `.abs()` and mask logic (`& | !`)
/// are not counted: they are bitwise operations.
pub fn of(tokens: &TokenStream) -> Result<Counts, String> {
    let block: syn::Block = syn::parse2(quote!({ #tokens }))
        .map_err(|e| format!("emitted code does not parse: {e}\n{tokens}"))?;
    let mut counter = Counter::default();
    counter.visit_block(&block);
    Ok(counter.0)
}

/// The operations of `tokens` (see [`of`]).
pub fn ops(tokens: &TokenStream) -> Result<Ops, String> {
    of(tokens).map(|c| c.ops)
}

#[derive(Default)]
struct Counter(Counts);

impl<'ast> Visit<'ast> for Counter {
    fn visit_expr_binary(&mut self, e: &'ast ExprBinary) {
        let ops = &mut self.0.ops;
        match e.op {
            BinOp::Add(_) | BinOp::Sub(_) | BinOp::AddAssign(_) | BinOp::SubAssign(_) => {
                ops.additions += 1;
            }
            BinOp::Mul(_) | BinOp::MulAssign(_) => ops.multiplications += 1,
            BinOp::Div(_) | BinOp::DivAssign(_) => ops.divisions += 1,
            BinOp::Lt(_) | BinOp::Le(_) | BinOp::Gt(_) | BinOp::Ge(_) => {
                self.0.decisions.comparisons += 1;
            }
            _ => {}
        }
        syn::visit::visit_expr_binary(self, e);
    }

    fn visit_expr_method_call(&mut self, e: &'ast ExprMethodCall) {
        match e.method.to_string().as_str() {
            "sqrt" => self.0.ops.square_roots += 1,
            "mul_add" => {
                self.0.ops.multiplications += 1;
                self.0.ops.additions += 1;
            }
            "gt" | "lt" | "ge" | "le" | "is_finite" => self.0.decisions.comparisons += 1,
            _ => {}
        }
        syn::visit::visit_expr_method_call(self, e);
    }

    fn visit_expr_call(&mut self, e: &'ast ExprCall) {
        if let Expr::Path(p) = &*e.func
            && p.path.segments.last().is_some_and(|s| s.ident == "select")
        {
            self.0.decisions.selects += 1;
        }
        syn::visit::visit_expr_call(self, e);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_operators_not_negations_or_mask_logic() {
        let code = quote! {
            let a = -(x * y) + z / w - q;
            let m = a.gt(b) & !c.is_finite();
            let s = V::select(m, a.sqrt(), a.abs());
            let f = a.mul_add(b, c);
        };
        let c = of(&code).expect("parses");
        assert_eq!(
            c.ops,
            Ops {
                additions: 3,
                multiplications: 2,
                divisions: 1,
                square_roots: 1,
            }
        );
        assert_eq!(
            c.decisions,
            Decisions {
                selects: 1,
                comparisons: 2,
            }
        );
    }
}
