//! λ eliminated after the linear rows, and the eigen step replaced by a quartic. The reduced
//! equations of the tilted location selections are three rows in two locations x, y and λ, each
//! a λ + q(x, y) = 0 with a a number and q of degree ≤ 2: λ multiplies inertia entries only, in
//! (17d–f) as in (31c–e), and the linear rows (17a–c) have no λ, so the eliminated locations'
//! affine forms carry none and no product of λ appears after the substitution. The row with
//! a ≠ 0 gives λ, the other two with λ eliminated are two conics in x and y, and their resultant
//! in y is a quartic in x whose four roots (Bezout for two conics, checked against the Gröbner
//! count over Z_p) are the x of the four solutions; y follows from the combination of the two
//! conics without y², which is linear in y, and λ from the row that gave it.
//!
//! For two conics Cᵢ = aᵢ y² + bᵢ(x) y + cᵢ(x) (aᵢ numbers, bᵢ of degree 1, cᵢ of degree 2):
//! Res_y(C₁, C₂) = D² − E F with D = a₁c₂ − a₂c₁, E = a₁b₂ − a₂b₁, F = b₁c₂ − b₂c₁ (degrees 2, 1,
//! 3: the quartic), and a₂C₁ − a₁C₂ = −(E y + D), so y = −D/E at each root where E ≠ 0.

use super::build::TemplateEquations;
use super::field::{Field, PRIMES, Rng};
use super::linear::{Reduced, Reduction};
use super::system::{Instance, PolySystem};

/// The slots of a reduced equation's coefficients: 1, x, y, w, x², x y, y² (w = λ).
pub const SLOTS: usize = 7;

/// The slot of w.
pub const W: usize = 3;

/// The slots of a conic (w eliminated): 1, x, y, x², x y, y².
pub const CONIC_SLOTS: usize = 6;

/// One reduced equation's coefficients in [`SLOTS`] order.
pub type Row = [u64; SLOTS];

/// A conic's coefficients in [`CONIC_SLOTS`] order.
pub type Conic = [u64; CONIC_SLOTS];

/// The conic form of a reduced selection.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Conics {
    /// Positions in the kept unknowns of the quartic's unknown x, of y (from the conics'
    /// combination) and of w, λ (from the row with a term in it).
    pub x: usize,
    pub y: usize,
    pub w: usize,
}

/// How a reduced monomial enters the conic rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    At(usize),
    /// A product of w with a kept unknown: its coefficient is a sum of products each with a
    /// factor of w's entry in an affine form, zero because no linear row has a term in w.
    Vanishes,
}

impl Conics {
    /// The slot of a monomial in the kept unknowns, `None` above degree two.
    pub fn slot(&self, m: &[u32]) -> Option<Slot> {
        if m[self.w] > 0 {
            return Some(if m[self.w] == 1 && m[self.x] == 0 && m[self.y] == 0 {
                Slot::At(W)
            } else {
                Slot::Vanishes
            })
            .filter(|_| m.iter().sum::<u32>() <= 2);
        }
        Some(Slot::At(match (m[self.x], m[self.y]) {
            (0, 0) => 0,
            (1, 0) => 1,
            (0, 1) => 2,
            (2, 0) => 4,
            (1, 1) => 5,
            (0, 2) => 6,
            _ => return None,
        }))
    }

    /// The rows of one reduced instance, `None` if a vanishing term does not vanish.
    pub fn rows(&self, instance: &Instance) -> Option<Vec<Row>> {
        instance
            .iter()
            .map(|terms| {
                let mut row = [0u64; SLOTS];
                for (m, v) in terms {
                    match self.slot(m)? {
                        Slot::At(s) => row[s] = *v,
                        Slot::Vanishes if *v == 0 => {}
                        Slot::Vanishes => return None,
                    }
                }
                Some(row)
            })
            .collect()
    }
}

/// The two conics of one instance's rows, λ eliminated by the first row with a term in it (the
/// runtime takes the largest; any such row gives the same pencil of conics, and so the same
/// quartic up to a constant factor), and that row's index.
pub fn conics_of(f: Field, rows: &[Row]) -> Option<([Conic; 2], usize)> {
    if rows.len() != 3 {
        return None;
    }
    let pivot = rows.iter().position(|r| r[W] != 0)?;
    let a = rows[pivot][W];
    let mut conics = [[0u64; CONIC_SLOTS]; 2];
    for (conic, j) in conics.iter_mut().zip((0..3).filter(|&e| e != pivot)) {
        for (k, s) in (0..SLOTS).filter(|&s| s != W).enumerate() {
            conic[k] = f.sub(f.mul(a, rows[j][s]), f.mul(rows[j][W], rows[pivot][s]));
        }
    }
    Some((conics, pivot))
}

/// A polynomial in x over Z_p, coefficient of x^k at k.
pub type Univariate = Vec<u64>;

fn mul(f: Field, a: &[u64], b: &[u64]) -> Univariate {
    let mut out = vec![0u64; a.len() + b.len() - 1];
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            out[i + j] = (out[i + j] + f.mul(x, y)) % f.p;
        }
    }
    out
}

fn sub(f: Field, a: &[u64], b: &[u64]) -> Univariate {
    (0..a.len().max(b.len()))
        .map(|k| {
            f.sub(
                a.get(k).copied().unwrap_or(0),
                b.get(k).copied().unwrap_or(0),
            )
        })
        .collect()
}

fn scale(f: Field, s: u64, a: &[u64]) -> Univariate {
    a.iter().map(|&x| f.mul(s, x)).collect()
}

/// The degree of `a` (`None` for the zero polynomial).
pub fn degree(a: &[u64]) -> Option<usize> {
    a.iter().rposition(|&x| x != 0)
}

/// The value of `a` at `x`.
pub fn value(f: Field, a: &[u64], x: u64) -> u64 {
    a.iter().rev().fold(0, |acc, &c| (f.mul(acc, x) + c) % f.p)
}

/// D, E, F of the two conics (module documentation): the quartic is D² − E F, and y = −D/E.
pub fn resultant_parts(f: Field, c: &[Conic; 2]) -> (Univariate, Univariate, Univariate) {
    let a = |i: usize| c[i][5];
    let b = |i: usize| vec![c[i][2], c[i][4]];
    let cc = |i: usize| vec![c[i][0], c[i][1], c[i][3]];
    let d = sub(f, &scale(f, a(0), &cc(1)), &scale(f, a(1), &cc(0)));
    let e = sub(f, &scale(f, a(0), &b(1)), &scale(f, a(1), &b(0)));
    let ff = sub(f, &mul(f, &b(0), &cc(1)), &mul(f, &b(1), &cc(0)));
    (d, e, ff)
}

/// The quartic D² − E F.
pub fn quartic(f: Field, c: &[Conic; 2]) -> Univariate {
    let (d, e, ff) = resultant_parts(f, c);
    sub(f, &mul(f, &d, &d), &mul(f, &e, &ff))
}

/// The monic gcd of two polynomials over Z_p (Euclid).
pub fn gcd(f: Field, a: &[u64], b: &[u64]) -> Univariate {
    let (mut a, mut b) = (a.to_vec(), b.to_vec());
    while let Some(db) = degree(&b) {
        // a mod b.
        let inv = f.inv(b[db]);
        while let Some(da) = degree(&a).filter(|&da| da >= db) {
            let factor = f.mul(a[da], inv);
            for k in 0..=db {
                a[da - db + k] = f.sub(a[da - db + k], f.mul(factor, b[k]));
            }
        }
        std::mem::swap(&mut a, &mut b);
    }
    match degree(&a) {
        Some(d) => {
            let inv = f.inv(a[d]);
            a[..=d].iter().map(|&x| f.mul(x, inv)).collect()
        }
        None => a,
    }
}

/// The derivative of `a`.
pub fn derivative(f: Field, a: &[u64]) -> Univariate {
    (1..a.len()).map(|k| f.mul(k as u64 % f.p, a[k])).collect()
}

/// Whether one reduced instance's quartic has degree `solutions` and distinct roots (its gcd with
/// its derivative a constant): then each root is the x of exactly one solution, and y follows
/// from the linear combination (E ≠ 0 there, or two solutions would share x and the quartic a
/// double root).
pub fn quartic_separates(f: Field, rows: &[Row], solutions: usize) -> bool {
    let Some((conics, _)) = conics_of(f, rows) else {
        return false;
    };
    let q = quartic(f, &conics);
    degree(&q) == Some(solutions) && degree(&gcd(f, &q, &derivative(f, &q))) == Some(0)
}

/// Instances per prime on which the quartic must separate the solutions.
const CHECKS_PER_PRIME: usize = 2;

/// Whether no linear row has a term in unknown `u` and every other equation's terms in it are
/// u¹ alone (a number times u): then the reduced equations are linear in u with constant
/// coefficients.
fn enters_linearly(system: &PolySystem, r: &Reduction, u: usize) -> bool {
    system.equations.iter().enumerate().all(|(e, eq)| {
        eq.terms.iter().all(|(m, _)| {
            m[u] == 0 || (!r.linear.contains(&e) && m[u] == 1 && m.iter().sum::<u32>() == 1)
        })
    })
}

/// The conic form of the reduced selection, when its structure allows it (three reduced
/// equations in two locations and λ, λ entering linearly with constant coefficients, the rest of
/// degree ≤ 2, four solutions) and the resultant in y (x, y: the two locations, in either
/// order) is a quartic of the generic solution count with distinct roots at random instances
/// over every prime.
pub fn conics(system: &PolySystem, r: &Reduction, solutions: usize, seed: u64) -> Option<Conics> {
    let lambda = system.n_unknowns() - 1;
    if r.kept.len() != 3 || r.equations.len() != 3 || solutions != 4 {
        return None;
    }
    let w = r.kept.iter().position(|&k| k == lambda)?;
    if !enters_linearly(system, r, lambda) {
        return None;
    }
    let reduced = Reduced {
        system,
        reduction: r,
    };
    let mut rng = Rng(seed ^ 0xC041_C500);
    let others: Vec<usize> = (0..3).filter(|&i| i != w).collect();
    [(others[0], others[1]), (others[1], others[0])]
        .map(|(x, y)| Conics { x, y, w })
        .into_iter()
        .find(|c| {
            let structural = r
                .equations
                .iter()
                .all(|terms| terms.iter().all(|(m, _)| c.slot(m).is_some()));
            structural
                && PRIMES.iter().all(|&p| {
                    let f = Field { p };
                    (0..CHECKS_PER_PRIME).all(|_| {
                        c.rows(&reduced.instance(f, &mut rng))
                            .is_some_and(|rows| quartic_separates(f, &rows, solutions))
                    })
                })
        })
}
