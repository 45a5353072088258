//! The singular-P theorem of Section 4.2, proved step by step on the conditions derived from
//! the block formulas: with the compatibility condition (20), condition (i) forces P = 0 (23a),
//! so (23b) leaves λ = 0 and full decoupling is impossible. Generation fails when a step fails,
//! so the report only ever shows a proof that was computed to hold. The same holds for the
//! factorisation behind the rank of Example III's normal equations (Appendix A).

use symbolica::prelude::*;

use crate::compatibility::{eq23_identity, skew_p, substitute};
use crate::conditions::{condition_i, condition_ii};
use crate::dense::Dense;
use crate::least_squares::LeastSquares;
use crate::model::Mount;
use crate::symbols::{Body, MountSet, var};

/// One statement of the proof and whether its expression expanded to zero.
pub struct Step {
    pub statement: &'static str,
    pub holds: bool,
}

/// The proof, every step of which holds.
pub struct Proof {
    steps: Vec<Step>,
}

impl Proof {
    /// The statements in the order of the proof.
    pub fn statements(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.steps.iter().map(|s| s.statement)
    }
}

fn zero(e: &Atom) -> bool {
    e.expand().is_zero()
}

/// Every step, computed for N = 4 fully populated powertrain mounts (the last step: for each
/// mount's term alone, hence for any N).
pub fn singular_p_steps() -> Vec<Step> {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, 4);
    let ci = condition_i(&mounts, Body::Powertrain);
    let cii = condition_ii(&mounts);
    let compat = substitute(&cii, &mounts);
    let skew = (&compat.p_matrix + &compat.p_matrix.transpose()).is_zero()
        && (&compat.p_matrix - &skew_p(&compat.p)).is_zero();
    let symbolic_det = skew_p(&[var("p1"), var("p2"), var("p3")]).det3();
    let per_mount = (1..=3).all(|i| {
        let m = vec![Mount::symbolic(MountSet::Powertrain, i)];
        let c = substitute(&condition_ii(&m), &m);
        eq23_identity(&c, &condition_i(&m, Body::Powertrain), Body::Powertrain)
            .iter()
            .all(zero)
    });
    vec![
        Step {
            statement: "P + P^T = 0 (P is skew-symmetric, layout of (23a))",
            holds: skew,
        },
        Step {
            statement: "det P = 0 for symbolic P1, P2, P3 (odd-order skew matrix)",
            holds: zero(&symbolic_det),
        },
        Step {
            statement: "det P = 0 for the derived P",
            holds: zero(&compat.p_matrix.det3()),
        },
        Step {
            statement: "rows 1–3 of (16b) equal rows 1–3 of (16a)",
            holds: (0..3).all(|r| zero(&(&cii[r] - &ci[r]))),
        },
        Step {
            statement: "P1, P2, P3 equal rows 1–3 of (16a), so (17a–c) force P = 0",
            holds: (0..3).all(|k| zero(&(&compat.p[k] - &ci[k]))),
        },
        Step {
            statement: "(ii) rows 4–6 after (20) − (i) rows 4–6 + (P r_g1,g2 − λ (I_x1, −I_xy1, \
                        −I_xz1)^T) = 0, so given (i), (ii) ⇔ (23b)",
            holds: eq23_identity(&compat, &ci, Body::Powertrain)
                .iter()
                .all(zero),
        },
        Step {
            statement: "the identity holds for each mount's term alone, hence for any N",
            holds: per_mount,
        },
    ]
}

/// The proof, or an error naming every step that failed.
pub fn singular_p() -> Result<Proof, String> {
    let steps = singular_p_steps();
    let failed: Vec<&str> = steps
        .iter()
        .filter(|s| !s.holds)
        .map(|s| s.statement)
        .collect();
    if failed.is_empty() {
        Ok(Proof { steps })
    } else {
        Err(format!(
            "the singular-P theorem (Section 4.2) fails at: {}",
            failed.join("; ")
        ))
    }
}

/// Why the normal equations of Appendix A are rank deficient.
pub const NORMAL_EQUATIONS_FACTOR: &str =
    "A = D^T L^T L D with D = ∂(P2, P3, P5, P6)/∂x (4×n), so rank A ≤ 4";

/// Checks [`NORMAL_EQUATIONS_FACTOR`] on a least-squares derivation.
pub fn normal_equations_factor(ls: &LeastSquares) -> Result<(), String> {
    let dense = |m: &[Vec<Atom>]| Dense::from_fn(m.len(), m[0].len(), |i, j| m[i][j].clone());
    let (d, l, a) = (dense(&ls.d), dense(&ls.l), dense(&ls.a));
    if (&a - &(&(&d.transpose() * &(&l.transpose() * &l)) * &d)).is_zero() {
        Ok(())
    } else {
        Err(format!(
            "least squares (N = {}): {NORMAL_EQUATIONS_FACTOR} fails",
            ls.n_mounts
        ))
    }
}
