//! The derived equations next to the printed ones (`printed`), equation by equation, with a
//! verdict: identical, the same equation up to a nonzero factor, or different (and how).

use symbolica::prelude::*;

use crate::compatibility::substitute;
use crate::conditions::{condition_i, condition_ii};
use crate::least_squares::{LeastSquares, P_NAMES};
use crate::linalg::jacobian;
use crate::model::Mount;
use crate::printed;
use crate::problem::{FrameReading, Plane, frame_condition_read};
use crate::specialise::{gamma_name, identical_mounts_in_gamma, reference_name};
use crate::symbols::{Axis, Body, InertiaEntry, LAMBDA, MountSet, inertia_name, var};

/// How a printed equation relates to the derived one.
#[derive(Debug, Clone)]
pub enum Verdict {
    Identical,
    /// derived = factor × printed.
    SameUpToFactor(Atom),
    /// derived − factor × printed (the factor giving the shortest difference).
    Differs {
        factor: Atom,
        difference: Atom,
    },
}

impl Verdict {
    pub fn agrees(&self) -> bool {
        !matches!(self, Verdict::Differs { .. })
    }

    pub fn describe(&self) -> String {
        match self {
            Verdict::Identical => "identical".to_string(),
            Verdict::SameUpToFactor(f) => format!("same equation, derived = ({f}) × printed"),
            Verdict::Differs { factor, difference } => {
                format!("differs: derived − ({factor}) × printed = {difference}")
            }
        }
    }
}

/// One derived/printed pair.
#[derive(Debug, Clone)]
pub struct Comparison {
    pub equation: String,
    pub derived: Atom,
    pub printed: Atom,
    pub verdict: Verdict,
}

fn is_zero(e: &Atom) -> bool {
    e.expand().is_zero() || e.together().expand().is_zero()
}

/// The verdict for `derived` against `printed`, trying the nonzero factors `factors`
/// (1 and −1 are always tried).
pub fn verdict(derived: &Atom, printed: &Atom, factors: &[Atom]) -> Verdict {
    if is_zero(&(derived - printed)) {
        return Verdict::Identical;
    }
    let mut all = vec![Atom::num(-1)];
    all.extend(factors.iter().cloned());
    for f in &all {
        if is_zero(&(derived - f * printed)) {
            return Verdict::SameUpToFactor(f.clone());
        }
    }
    let mut best: Option<(Atom, Atom)> = None;
    for f in std::iter::once(Atom::num(1)).chain(all) {
        let d = (derived - &f * printed).expand();
        let better = best.as_ref().is_none_or(|(_, b)| d.nterms() < b.nterms());
        if better {
            best = Some((f, d));
        }
    }
    let (factor, difference) = best.unwrap_or((Atom::num(1), Atom::num(0)));
    Verdict::Differs { factor, difference }
}

fn compare(equation: &str, derived: &Atom, printed: &Atom, factors: &[Atom]) -> Comparison {
    Comparison {
        equation: equation.to_string(),
        derived: derived.expand(),
        printed: printed.expand(),
        verdict: verdict(derived, printed, factors),
    }
}

const LETTERS: [&str; 6] = ["a", "b", "c", "d", "e", "f"];

/// (17a–f), (18a–c), (21a–c), (22a–c), (28a–c) for `n` fully populated mounts.
pub fn general_conditions(n: usize) -> Vec<Comparison> {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, n);
    let ci = condition_i(&mounts, Body::Powertrain);
    let cii = condition_ii(&mounts);
    let compat = substitute(&cii, &mounts);
    let mut out = Vec::new();
    for (k, p) in printed::eq17(n).iter().enumerate() {
        out.push(compare(&format!("(17{})", LETTERS[k]), &ci[k], p, &[]));
    }
    for (k, p) in printed::eq18(n).iter().enumerate() {
        out.push(compare(&format!("(18{})", LETTERS[k]), &cii[3 + k], p, &[]));
    }
    for (k, p) in printed::eq21(n).iter().enumerate() {
        out.push(compare(
            &format!("(21{})", LETTERS[k]),
            &compat.eq21[k],
            p,
            &[],
        ));
    }
    for (k, p) in printed::eq22(n).iter().enumerate() {
        out.push(compare(
            &format!("(22{}) P{}", LETTERS[k], k + 1),
            &compat.p[k],
            p,
            &[],
        ));
    }
    let lambda = var(LAMBDA);
    let sums = [
        ci[3].replace(lambda.clone()).with(Atom::num(0)),
        -ci[4].replace(lambda.clone()).with(Atom::num(0)),
        -ci[5].replace(lambda.clone()).with(Atom::num(0)),
    ];
    for (k, p) in printed::eq28(n).iter().enumerate() {
        out.push(compare(
            &format!("(28{}) P{}", LETTERS[k], k + 4),
            &sums[k],
            p,
            &[],
        ));
    }
    out
}

fn r0(axis: Axis) -> Atom {
    var(&reference_name(axis, MountSet::Powertrain))
}

fn gamma(axis: Axis, i: usize) -> Atom {
    var(&gamma_name(axis, MountSet::Powertrain, i))
}

/// (26a–e) and the rows of (27): condition (i) for four identical mounts in γ.
pub fn gamma_conditions() -> Vec<Comparison> {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, 4);
    let ci: Vec<Atom> = condition_i(&mounts, Body::Powertrain)
        .iter()
        .map(|e| identical_mounts_in_gamma(e, 4))
        .collect();
    let rx0 = r0(Axis::X);
    let factors = [
        rx0.clone(),
        -&rx0,
        Atom::num(1) / &rx0,
        Atom::num(-1) / &rx0,
    ];
    let mut out = Vec::new();
    for (k, p) in printed::eq26().iter().enumerate() {
        out.push(compare(
            &format!("(26{})", LETTERS[k]),
            &ci[k + 1],
            p,
            &factors,
        ));
    }
    let (a, y) = printed::eq27();
    let unknowns = [
        gamma(Axis::Y, 2),
        gamma(Axis::Y, 4),
        gamma(Axis::Z, 2),
        gamma(Axis::Z, 4),
    ];
    let derived_rows = [&ci[1], &ci[2], &ci[4], &ci[5]];
    for (row, derived) in derived_rows.iter().enumerate() {
        let lhs = a[row]
            .iter()
            .zip(&unknowns)
            .fold(Atom::num(0), |acc, (c, g)| acc + c * g);
        let residual = lhs - &y[row];
        out.push(compare(
            &format!("(27) row {}", row + 1),
            derived,
            &residual,
            &factors,
        ));
    }
    out
}

/// The solved set of Example III in γ.
pub fn example_iii_gamma() -> Vec<Atom> {
    let mut v: Vec<Atom> = (1..=4).map(|i| gamma(Axis::Y, i)).collect();
    v.extend((2..=4).map(|i| gamma(Axis::Z, i)));
    v
}

/// ψ (Section 5.3 and Appendix A), (29a–d), (A-8)–(A-21) against the derived least squares of
/// Example III (`ls` must be the four-mount Example III derivation).
/// The printed table with the paper's identical mounts, in γ.
fn printed_a13_in_gamma() -> Vec<Vec<Atom>> {
    printed::table_a13()
        .iter()
        .map(|row| {
            row.iter()
                .map(|e| identical_mounts_in_gamma(e, 4))
                .collect()
        })
        .collect()
}

pub fn least_squares(ls: &LeastSquares) -> Vec<Comparison> {
    let mut out = Vec::new();
    let ix = var(&inertia_name(InertiaEntry::Ix, Body::Powertrain));
    let lambda = var(LAMBDA);
    let held = |e: &Atom| e.replace(var("P4")).with(&lambda * &ix).expand();
    for (k, (s, a)) in printed::psi_section_5_3()
        .iter()
        .zip(printed::psi_appendix_a().iter())
        .enumerate()
    {
        let d = &ls.residuals_in_p[k];
        out.push(compare(
            &format!("ψ{} (Section 5.3)", k + 1),
            d,
            &held(s),
            &[],
        ));
        out.push(compare(
            &format!("ψ{} (Appendix A, A-{})", k + 1, k + 1),
            d,
            &held(a),
            &[],
        ));
    }

    let p_gamma: Vec<Atom> =
        ls.p.iter()
            .map(|e| identical_mounts_in_gamma(e, 4))
            .collect();
    let names = ["(29a) P2", "(29b) P3", "(29c) P5", "(29d) P6"];
    for ((name, d), p) in names.iter().zip(&p_gamma).zip(printed::eq29().iter()) {
        out.push(compare(name, d, p, &[]));
    }

    let vs = derived_varsigma(ls);
    let vs_names = [
        "(A-8) ς_n0",
        "(A-9) ς_n2",
        "(A-10) ς_n3",
        "(A-11) ς_n5",
        "(A-12) ς_n6",
    ];
    for ((name, d), p) in vs_names.iter().zip(&vs).zip(printed::varsigma().iter()) {
        out.push(compare(name, d, p, &[]));
    }

    // ∂P/∂γ.
    let g = example_iii_gamma();
    let d_gamma = jacobian(&p_gamma, &g);
    let table = printed_a13_in_gamma();
    let row_names = [
        "γy_m1", "γy_m2", "γy_m3", "γy_m4", "γz_m2", "γz_m3", "γz_m4",
    ];
    let col_names = ["P2", "P3", "P5", "P6"];
    for (n, row) in table.iter().enumerate() {
        for (k, entry) in row.iter().enumerate() {
            let name = format!("(A-13) ∂{}/∂{}", col_names[k], row_names[n]);
            out.push(compare(&name, &d_gamma[k][n], entry, &[]));
        }
    }

    out.extend(normal_equations(ls, &printed::varsigma(), "printed ς"));
    out.extend(normal_equations(ls, &vs, "derived ς"));
    out
}

/// ς_n0, ς_n2, ς_n3, ς_n5, ς_n6 derived from ψ: ∂J/∂γ_n = Σ_p ψ_p Σ_k L_pk dP_k, in the
/// symbols dP_k = ∂P_k/∂γ_n.
pub fn derived_varsigma(ls: &LeastSquares) -> Vec<Atom> {
    let dp: Vec<Atom> = ["dP2", "dP3", "dP5", "dP6"]
        .iter()
        .map(|s| var(s))
        .collect();
    let grad = ls
        .residuals_in_p
        .iter()
        .zip(&ls.l)
        .fold(Atom::num(0), |acc, (psi, lrow)| {
            let dpsi = lrow
                .iter()
                .zip(&dp)
                .fold(Atom::num(0), |a, (l, d)| a + l * d);
            acc + psi * dpsi
        })
        .expand();
    let vs0 = P_NAMES
        .iter()
        .fold(grad.clone(), |acc, s| {
            acc.replace(var(s)).with(Atom::num(0))
        })
        .expand();
    let mut vs = vec![vs0];
    vs.extend(
        ["P2", "P3", "P5", "P6"]
            .iter()
            .map(|p| grad.derivative(crate::symbols::sym(p)).expand()),
    );
    vs
}

/// –(A-21) built from and the given ς (printed or derived), against the normal
/// equations of J in γ.
pub fn normal_equations(ls: &LeastSquares, sigma: &[Atom], which: &str) -> Vec<Comparison> {
    let g = example_iii_gamma();
    let table = printed_a13_in_gamma();
    let dp: Vec<Atom> = ["dP2", "dP3", "dP5", "dP6"]
        .iter()
        .map(|s| var(s))
        .collect();
    let psi_gamma: Vec<Atom> = ls
        .residuals
        .iter()
        .map(|r| identical_mounts_in_gamma(&r.residual, 4))
        .collect();
    let j = psi_gamma.iter().fold(Atom::num(0), |acc, p| acc + p * p) * Atom::num((1, 2));
    let grad_j: Vec<Atom> = g
        .iter()
        .map(|v| j.derivative(v.get_symbol().expect("γ")).expand())
        .collect();
    let a_derived = jacobian(&grad_j, &g);
    let y_derived: Vec<Atom> = grad_j
        .iter()
        .map(|e| {
            let z = g.iter().fold(e.clone(), |acc, v| {
                acc.replace(v.clone()).with(Atom::num(0))
            });
            (-z).expand()
        })
        .collect();
    let (a_printed, y_printed) = printed::a14_a21();
    let vs_symbols: Vec<Atom> = ["vs0", "vs2", "vs3", "vs5", "vs6"]
        .iter()
        .map(|s| var(s))
        .collect();
    let fill = |template: &Atom, n: usize| -> Atom {
        let mut e = template.clone();
        for (s, v) in vs_symbols.iter().zip(sigma) {
            e = e.replace(s.clone()).with(v.clone());
        }
        for (d, t) in dp.iter().zip(&table[n]) {
            e = e.replace(d.clone()).with(t.clone());
        }
        identical_mounts_in_gamma(&e, 4)
    };
    let mut out = Vec::new();
    for n in 0..7 {
        for (jdx, t) in a_printed.iter().enumerate() {
            out.push(compare(
                &format!("(A-{}) A_{}{} with {which}", 14 + jdx, n + 1, jdx + 1),
                &a_derived[n][jdx],
                &fill(t, n),
                &[],
            ));
        }
        out.push(compare(
            &format!("(A-21) Y_{} with {which}", n + 1),
            &y_derived[n],
            &fill(&y_printed, n),
            &[],
        ));
    }
    out
}

/// (31a–e) for `n` frame mounts in the mounting plane.
pub fn frame(n: usize) -> Vec<Comparison> {
    frame_read(n, FrameReading::Derived)
}

/// (31a–e) for `n` frame mounts in the mounting plane, in the given reading.
pub fn frame_read(n: usize, reading: FrameReading) -> Vec<Comparison> {
    let system = frame_condition_read(n, Plane::Mounting, reading);
    system
        .equations
        .iter()
        .zip(printed::eq31(n).iter())
        .map(|(eq, p)| compare(&eq.label, &eq.residual, p, &[]))
        .collect()
}

/// (B1–B3) for both bodies and (30a–c) = (B7–B9).
pub fn alignment() -> Vec<Comparison> {
    use crate::alignment::{alignment_conditions, tra_direction_times_det};
    let mut out = Vec::new();
    for (body, tag) in [(Body::Powertrain, "g1"), (Body::Frame, "g2")] {
        let derived = tra_direction_times_det(body);
        for (k, p) in printed::eq_b1_b3(tag).iter().enumerate() {
            out.push(compare(&format!("(B{}) {tag}", k + 1), &derived[k], p, &[]));
        }
    }
    let derived = alignment_conditions();
    for (k, p) in printed::eq30().iter().enumerate() {
        out.push(compare(
            &format!("(30{}) = (B{})", LETTERS[k], k + 7),
            &derived[k],
            p,
            &[],
        ));
    }
    out
}
