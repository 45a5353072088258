//! The operation counts of the registry and of DERIVATION.md §7 against the generated files
//! themselves: every kernel's functions are parsed with syn and their arithmetic operators
//! counted here, independently of the generator's count, then composed as each kernel calls
//! them. Only the hand-written support code the kernels call (roots of the quadratic, the
//! Newton update, the Gram matrix) enters as the generator's constants.

use std::collections::HashMap;

use rollaxis_derive::codegen::ops::Ops;
use syn::visit::Visit;

use crate::generated::{ALIGNMENT_KERNELS, KERNELS, OperationCount, Problem};

/// + − × ÷ and √ of a function body; negations and bitwise mask logic are not counted.
#[derive(Default)]
struct Arithmetic(Ops);

impl<'ast> Visit<'ast> for Arithmetic {
    fn visit_expr_binary(&mut self, e: &'ast syn::ExprBinary) {
        use syn::BinOp::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Sub, SubAssign};
        match e.op {
            Add(_) | Sub(_) | AddAssign(_) | SubAssign(_) => self.0.additions += 1,
            Mul(_) | MulAssign(_) => self.0.multiplications += 1,
            Div(_) | DivAssign(_) => self.0.divisions += 1,
            _ => {}
        }
        syn::visit::visit_expr_binary(self, e);
    }

    fn visit_expr_method_call(&mut self, e: &'ast syn::ExprMethodCall) {
        if e.method == "sqrt" {
            self.0.square_roots += 1;
        }
        syn::visit::visit_expr_method_call(self, e);
    }
}

/// The names of the functions a body calls.
#[derive(Default)]
struct Calls(Vec<String>);

impl<'ast> Visit<'ast> for Calls {
    fn visit_expr_call(&mut self, e: &'ast syn::ExprCall) {
        if let syn::Expr::Path(p) = &*e.func
            && let Some(last) = p.path.segments.last()
        {
            self.0.push(last.ident.to_string());
        }
        syn::visit::visit_expr_call(self, e);
    }
}

/// Every function of the generated Rust files, by name.
fn functions() -> HashMap<String, syn::ItemFn> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated");
    let mut out = HashMap::new();
    let mut dirs = vec![std::path::PathBuf::from(root)];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).expect("generated/") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).expect("generated file");
                let file = syn::parse_file(&text).expect("generated Rust parses");
                for item in file.items {
                    if let syn::Item::Fn(f) = item {
                        out.insert(f.sig.ident.to_string(), f);
                    }
                }
            }
        }
    }
    out
}

struct Generated(HashMap<String, syn::ItemFn>);

impl Generated {
    fn function(&self, name: &str) -> &syn::ItemFn {
        self.0
            .get(name)
            .unwrap_or_else(|| panic!("no function {name}"))
    }

    fn ops(&self, name: &str) -> Ops {
        let mut a = Arithmetic::default();
        a.visit_item_fn(self.function(name));
        a.0
    }

    /// The one function with `prefix` that `name` calls.
    fn callee(&self, name: &str, prefix: &str) -> String {
        let mut calls = Calls::default();
        calls.visit_item_fn(self.function(name));
        let mut found: Vec<String> = calls
            .0
            .into_iter()
            .filter(|c| c.starts_with(prefix))
            .collect();
        found.dedup();
        assert_eq!(found.len(), 1, "{name} calls {found:?}");
        found.remove(0)
    }
}

fn registry(c: &OperationCount) -> Ops {
    Ops {
        additions: c.additions,
        multiplications: c.multiplications,
        divisions: c.divisions,
        square_roots: c.square_roots,
    }
}

/// The §7 table's operations of `name`, (total, +, ×, ÷, √).
fn report_row(report: &str, name: &str) -> [usize; 5] {
    let row = report
        .lines()
        .find(|l| l.starts_with(&format!("| `{name}` |")))
        .unwrap_or_else(|| panic!("no §7 row for {name}"));
    let cell = row.trim_end_matches('|').rsplit('|').next().expect("cell");
    let numbers: Vec<usize> = cell
        .split(|c: char| !c.is_ascii_digit())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().expect("number"))
        .collect();
    numbers.try_into().expect("five numbers")
}

#[test]
fn kernel_operation_counts_are_those_of_the_generated_code() {
    let code = Generated(functions());
    let report = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated/DERIVATION.md"
    ))
    .expect("DERIVATION.md");
    for k in KERNELS {
        let n = k.solved.len();
        let name = k.name;
        let counted = if matches!(k.problem, Problem::LeastSquares) {
            // The system and its solve, the minimum-norm locations (the support code's Gram
            // matrix and a second solve), the quadratic of (17d) and its roots.
            let solver = code.callee(&format!("{name}_affine"), "pivoted_solve_");
            let m: usize = solver
                .split('_')
                .nth(2)
                .and_then(|m| m.parse().ok())
                .expect("pivoted_solve_<m>_<rhs>");
            let solve = code.ops(&solver);
            code.ops(&format!("{name}_system"))
                + solve
                + Ops::gram(m, n)
                + code.ops(&format!("{name}_minimum_norm"))
                + solve
                + code.ops(&format!("{name}_roots"))
                + Ops::quadratic_and_locations(n)
        } else {
            // The entries, the LU and two solves, the quadratic, its roots, and per root the
            // residuals, a solve and the support code's Newton update.
            let lanes = format!("{name}_lanes");
            let factor = code.ops(&code.callee(&lanes, "lu_factor_"));
            let solve = code.ops(&code.callee(&lanes, "lu_solve_"));
            let newton = code.ops(&format!("{name}_residuals")) + solve + Ops::newton_step(n);
            code.ops(&format!("{name}_entries"))
                + factor
                + solve
                + solve
                + code.ops(&lanes)
                + Ops::quadratic_roots()
                + newton
                + newton
        };
        assert_eq!(registry(&k.operation_count), counted, "{name}");
        let c = counted;
        assert_eq!(
            report_row(&report, name),
            [
                c.total(),
                c.additions,
                c.multiplications,
                c.divisions,
                c.square_roots
            ],
            "{name}"
        );
    }
    for k in ALIGNMENT_KERNELS {
        let counted = code.ops(&format!("{}_core", k.name));
        assert_eq!(registry(&k.operation_count), counted, "{}", k.name);
    }
}
