//! Tolerance analysis of a built layout: every toleranced parameter (a solved location as much
//! as a fixed one, since both are manufactured) is drawn uniformly within ± its tolerance, and
//! the as-built design — not solved again — is judged by three responses:
//!
//! - Ω_TRA: √λ/2π with λ = K e4 · M e4 / |M e4|², the projection that gives λ at a root (the
//!   Rayleigh quotient of the TRA roll for M e4 ∥ e4); stationary in the mode shape at a decoupled
//!   design, so it is the roll mode's frequency to first order;
//! - the θx kinetic energy fraction of the coupled 12-DOF mode with the largest one (the sweep's
//!   score, `sweep::score`);
//! - the residual of the solved condition ((16a) for the powertrain), |K e4 − λ M e4|₂ relative
//!   to the size of its terms: zero at the design, so its spread is what the tolerances cost.
//!
//! First order: each response linearised at the nominal design (its partial derivatives in every
//! toleranced parameter, by the differences of `design::sensitivity`), so the mean is the
//! nominal value and the variance Σ (∂f/∂p σ_p)² with σ_p = t/√3 for ±t uniform; for the residual
//! vector E|r|² = |r0|² + Σ σ_p² |∂r/∂p|². Monte Carlo: `samples` draws (counter-based randomness,
//! so the result does not depend on the thread count) through the same responses.

use nalgebra::DVector;
use rayon::prelude::*;

use crate::assembly::assemble;
use crate::design::numeric::{Condition, condition_residual, roll_columns};
use crate::design::parameters::GammaDesign;
use crate::design::perturb;
use crate::design::sensitivity::{Method, difference};
use crate::design_file::plausible::{self, short};
use crate::sweep::parameter::SweepParameter;
use crate::sweep::random;
use crate::sweep::score::roll_energy_fraction;

/// How a `--tol` states its half-width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HalfWidth {
    /// In the parameter's own unit.
    Absolute(f64),
    /// A fraction of the parameter's value (`10%` is 0.1).
    Relative(f64),
}

/// One `--tol PATTERN=±WIDTH`: a name, or a pattern with `*` for any characters.
#[derive(Debug, Clone, PartialEq)]
pub struct ToleranceSpec {
    pub pattern: String,
    pub half_width: HalfWidth,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ToleranceError {
    #[error("`{0}` is not PATTERN=±WIDTH (e.g. gy_m*=±0.005 or k*_m*=+-10%)")]
    Syntax(String),
    #[error("`{text}`: the half-width must be a finite number ≥ 0 after ± (or +-): {reason}")]
    Width { text: String, reason: String },
    #[error(
        "`{0}` matches no parameter of this design (locations gy_m2, stiffnesses kz_m2_n_per_m, \
         angles phix_m2_deg, inertia entries ix1_kg_m2; `*` matches any characters between two \
         `_`, the unit may be left out)"
    )]
    NoMatch(String),
    #[error("`{parameter}` is matched by both `{first}` and `{second}`")]
    Twice {
        parameter: String,
        first: String,
        second: String,
    },
    #[error(
        "Monte Carlo sample {sample} has an inertia matrix that no rigid body has (not positive \
         definite, or a moment above the sum of the other two, Eq. 19): narrow the inertia \
         tolerances"
    )]
    Unphysical { sample: u64 },
    #[error("`{text}`: {parameter} ± {width} leaves the range of the parameter ({reason})")]
    Range {
        text: String,
        parameter: String,
        width: f64,
        reason: &'static str,
    },
    /// Wider than a tolerance can plausibly be (`design_file::plausible`).
    #[error("`{text}`: {parameter} {reason}")]
    Implausible {
        text: String,
        parameter: String,
        reason: String,
    },
}

impl std::str::FromStr for ToleranceSpec {
    type Err = ToleranceError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let (pattern, width) = text
            .split_once('=')
            .ok_or_else(|| ToleranceError::Syntax(text.to_string()))?;
        let width = width.trim();
        let rest = width
            .strip_prefix('±')
            .or_else(|| width.strip_prefix("+-"))
            .ok_or_else(|| ToleranceError::Width {
                text: text.to_string(),
                reason: "no ± or +- before the width".into(),
            })?;
        let (number, relative) = match rest.strip_suffix('%') {
            Some(n) => (n, true),
            None => (rest, false),
        };
        let value: f64 = number.trim().parse().map_err(|_| ToleranceError::Width {
            text: text.to_string(),
            reason: format!("`{}` is not a number", number.trim()),
        })?;
        if !value.is_finite() || value < 0.0 {
            return Err(ToleranceError::Width {
                text: text.to_string(),
                reason: format!("{value} is not finite and ≥ 0"),
            });
        }
        let pattern = pattern.trim();
        if pattern.is_empty() {
            return Err(ToleranceError::Syntax(text.to_string()));
        }
        Ok(Self {
            pattern: pattern.to_string(),
            half_width: if relative {
                HalfWidth::Relative(value / 100.0)
            } else {
                HalfWidth::Absolute(value)
            },
        })
    }
}

impl std::fmt::Display for ToleranceSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.half_width {
            HalfWidth::Absolute(w) => write!(f, "{}=±{w}", self.pattern),
            HalfWidth::Relative(w) => write!(f, "{}=±{}%", self.pattern, w * 100.0),
        }
    }
}

/// Glob within one part: `*` matches any run of characters, everything else itself.
fn matches_part(pattern: &str, part: &str) -> bool {
    let pieces: Vec<&str> = pattern.split('*').collect();
    if pieces.len() == 1 {
        return pattern == part;
    }
    let (first, last) = (pieces[0], pieces[pieces.len() - 1]);
    if part.len() < first.len() + last.len() || !part.starts_with(first) || !part.ends_with(last) {
        return false;
    }
    let mut rest = &part[first.len()..part.len() - last.len()];
    for middle in &pieces[1..pieces.len() - 1] {
        match rest.find(middle) {
            Some(i) => rest = &rest[i + middle.len()..],
            None => return false,
        }
    }
    true
}

/// The units that end parameter names; a pattern may leave them out (`k*_m*`).
const UNITS: [&str; 4] = ["_n_per_m", "_deg", "_kg_m2", "_m"];

/// A pattern matches a name part by part (parts separated by `_`, `*` never crosses one), the
/// whole name or the name without its unit: `k*_m*` is every stiffness of a powertrain mount,
/// not of a frame mount (`kx_b1_n_per_m` ends in `_m` too).
fn matches(pattern: &str, name: &str) -> bool {
    let by_parts = |name: &str| {
        let (p, n): (Vec<&str>, Vec<&str>) =
            (pattern.split('_').collect(), name.split('_').collect());
        p.len() == n.len() && p.iter().zip(&n).all(|(a, b)| matches_part(a, b))
    };
    let stripped = UNITS.iter().find_map(|u| name.strip_suffix(u));
    by_parts(name) || stripped.is_some_and(by_parts)
}

/// One toleranced parameter: nominal value and absolute half-width of its uniform distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    pub parameter: SweepParameter,
    pub nominal: f64,
    pub half_width: f64,
}

/// The toleranced parameters of `design`, in the design's parameter order; every spec must match
/// one and no parameter may be matched twice.
pub fn resolve(
    design: &GammaDesign,
    specs: &[ToleranceSpec],
) -> Result<Vec<Tolerance>, ToleranceError> {
    let all = perturb::all(design);
    let mut owner: Vec<Option<usize>> = vec![None; all.len()];
    for (s, spec) in specs.iter().enumerate() {
        let mut any = false;
        for (i, p) in all.iter().enumerate() {
            if !matches(&spec.pattern, &p.to_string()) {
                continue;
            }
            any = true;
            if let Some(first) = owner[i] {
                return Err(ToleranceError::Twice {
                    parameter: p.to_string(),
                    first: specs[first].to_string(),
                    second: spec.to_string(),
                });
            }
            owner[i] = Some(s);
        }
        if !any {
            return Err(ToleranceError::NoMatch(spec.pattern.clone()));
        }
    }
    let reference_m = design
        .powertrain_reference_tra_m
        .norm()
        .max(design.frame_reference_tra_m.norm());
    let mut out = Vec::new();
    for (p, o) in all.iter().zip(owner) {
        let Some(s) = o else { continue };
        let nominal = perturb::get(design, *p).unwrap_or_default();
        let half_width = match specs[s].half_width {
            HalfWidth::Absolute(w) => w,
            HalfWidth::Relative(f) => f * nominal.abs(),
        };
        if p.must_be_positive() && half_width >= nominal {
            return Err(ToleranceError::Range {
                text: specs[s].to_string(),
                parameter: p.to_string(),
                width: half_width,
                reason: "it must stay positive",
            });
        }
        check_plausible(&specs[s], *p, nominal, half_width, reference_m)?;
        if half_width > 0.0 {
            out.push(Tolerance {
                parameter: *p,
                nominal,
                half_width,
            });
        }
    }
    Ok(out)
}

/// A tolerance no wider than a built part plausibly deviates: a relative one at most 100 % of
/// the value, one on a location γ at most the mount's reference distance (γ = 1, Eq. 25), one on
/// r_g1,g2 at most `reference_m` (the longer of the two reference locations r_0), and the
/// as-built range nominal ± half-width within the range a design file may give the quantity.
fn check_plausible(
    spec: &ToleranceSpec,
    parameter: SweepParameter,
    nominal: f64,
    half_width: f64,
    reference_m: f64,
) -> Result<(), ToleranceError> {
    let implausible = |reason: String| ToleranceError::Implausible {
        text: spec.to_string(),
        parameter: parameter.to_string(),
        reason,
    };
    if let HalfWidth::Relative(f) = spec.half_width
        && f > plausible::TOLERANCE_FRACTION_MAX
    {
        return Err(implausible(format!(
            "± {} % is wider than a tolerance: a relative tolerance is at most {} % of the value",
            short(100.0 * f),
            short(100.0 * plausible::TOLERANCE_FRACTION_MAX)
        )));
    }
    if parameter.gamma().is_some() && half_width > plausible::TOLERANCE_GAMMA_MAX {
        return Err(implausible(format!(
            "± {} is wider than a tolerance: a location tolerance is at most ± {} in γ (the \
             mount's reference distance s r_0 from the c.g., Eq. 25)",
            short(half_width),
            short(plausible::TOLERANCE_GAMMA_MAX)
        )));
    }
    if let SweepParameter::Offset { .. } = parameter
        && half_width > plausible::TOLERANCE_OFFSET_REFERENCES_MAX * reference_m
    {
        return Err(implausible(format!(
            "± {} m is wider than a tolerance: an offset tolerance is at most the design's \
             reference distance |r_0| = {} m (Eq. 25)",
            short(half_width),
            short(plausible::TOLERANCE_OFFSET_REFERENCES_MAX * reference_m)
        )));
    }
    for value in [nominal - half_width, nominal + half_width] {
        parameter
            .check_plausible(value)
            .map_err(|reason| implausible(format!("± {} as built {reason}", short(half_width))))?;
    }
    Ok(())
}

/// The three responses of one as-built design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Responses {
    pub omega_hz: f64,
    /// θx energy fraction of the coupled roll mode, in [0, 1].
    pub roll_fraction: f64,
    /// |K e4 − λ M e4|₂ relative to the size of its terms.
    pub residual: f64,
}

/// The residual vector relative to its terms, and λ from the roll columns.
fn roll_state(condition: Condition, design: &GammaDesign) -> (f64, DVector<f64>) {
    let a = assemble(&design.system());
    let (k, m) = roll_columns(condition, &a);
    let lambda = k.dot(&m) / m.norm_squared();
    let (r, scale) = condition_residual(condition, &a, lambda);
    (lambda, DVector::from_column_slice(r.as_slice()) / scale)
}

/// The sweep's score; a design whose matrices do not assemble has no roll mode (0).
fn roll_fraction(design: &GammaDesign) -> f64 {
    roll_energy_fraction(design).unwrap_or(0.0)
}

fn omega_of(lambda: f64) -> f64 {
    lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
}

pub fn responses(condition: Condition, design: &GammaDesign) -> Responses {
    let (lambda, r) = roll_state(condition, design);
    Responses {
        omega_hz: omega_of(lambda),
        roll_fraction: roll_fraction(design),
        residual: r.norm(),
    }
}

/// Mean and standard deviation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Spread {
    pub mean: f64,
    pub std: f64,
}

/// First-order and Monte Carlo statistics of one response; for the residual `first_order.std`
/// holds the root mean square (its mean to first order is not defined by a linearisation).
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseStudy {
    pub nominal: f64,
    pub first_order: Spread,
    pub monte_carlo: Spread,
    /// Root mean square of the Monte Carlo samples.
    pub monte_carlo_rms: f64,
    pub samples: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    pub tolerances: Vec<Tolerance>,
    pub omega_hz: ResponseStudy,
    pub roll_fraction: ResponseStudy,
    /// For the residual, `first_order.std` is the first-order RMS.
    pub residual: ResponseStudy,
}

fn with(design: &GammaDesign, p: SweepParameter, v: f64) -> GammaDesign {
    let mut d = design.clone();
    perturb::set(&mut d, p, v);
    d
}

fn spread(samples: &[f64]) -> (Spread, f64) {
    let n = samples.len() as f64;
    // Two passes: the correction takes out the rounding of the plain sum, so that identical
    // samples (a response no toleranced parameter moves) have their own value as mean, std 0.
    let first = samples.iter().sum::<f64>() / n;
    let mean = first + samples.iter().map(|v| v - first).sum::<f64>() / n;
    let var = samples.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    let rms = (samples.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
    (
        Spread {
            mean,
            std: var.sqrt(),
        },
        rms,
    )
}

/// The as-built design of sample `index`.
fn sample(design: &GammaDesign, tolerances: &[Tolerance], key: u64, index: u64) -> GammaDesign {
    let mut d = design.clone();
    for (j, t) in tolerances.iter().enumerate() {
        let u = random::unit(random::stream_key(key, j as u64), index);
        perturb::set(
            &mut d,
            t.parameter,
            t.nominal + t.half_width * (2.0 * u - 1.0),
        );
    }
    d
}

/// First-order and Monte Carlo statistics of the responses of `design` (a solved layout) under
/// `tolerances`, with `samples` draws from `seed`.
pub fn study(
    condition: Condition,
    design: &GammaDesign,
    tolerances: Vec<Tolerance>,
    samples: u64,
    seed: u64,
) -> Result<Study, ToleranceError> {
    let nominal = responses(condition, design);
    let (_, r0) = roll_state(condition, design);
    let mut var_omega = 0.0;
    let mut var_fraction = 0.0;
    let mut mean_square_residual = r0.norm_squared();
    for t in &tolerances {
        let h = perturb::step(design, t.parameter, t.nominal).min(t.half_width);
        let sigma2 = t.half_width * t.half_width / 3.0;
        let f = |v: f64| {
            let d = with(design, t.parameter, v);
            let (lambda, r) = roll_state(condition, &d);
            let mut out = r.clone().insert_rows(0, 2, 0.0);
            out[0] = omega_of(lambda);
            out[1] = roll_fraction(&d);
            out
        };
        let g = difference(&f, t.nominal, h, Method::Richardson);
        var_omega += g[0] * g[0] * sigma2;
        var_fraction += g[1] * g[1] * sigma2;
        mean_square_residual += g.rows(2, 6).norm_squared() * sigma2;
    }
    let key = random::stream_key(seed, 0x7015);
    // Collected in order, so that the sample an error names is the first one, on any thread count.
    let drawn: Vec<Responses> = (0..samples)
        .into_par_iter()
        .map(|i| {
            let built = sample(design, &tolerances, key, i);
            if physical(&built) {
                Ok(responses(condition, &built))
            } else {
                Err(ToleranceError::Unphysical { sample: i })
            }
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<_, _>>()?;
    let study_of = |nominal: f64, first_order: Spread, values: Vec<f64>| {
        let (monte_carlo, monte_carlo_rms) = spread(&values);
        ResponseStudy {
            nominal,
            first_order,
            monte_carlo,
            monte_carlo_rms,
            samples: values,
        }
    };
    Ok(Study {
        omega_hz: study_of(
            nominal.omega_hz,
            Spread {
                mean: nominal.omega_hz,
                std: var_omega.sqrt(),
            },
            drawn.iter().map(|r| r.omega_hz).collect(),
        ),
        roll_fraction: study_of(
            nominal.roll_fraction,
            Spread {
                mean: nominal.roll_fraction,
                std: var_fraction.sqrt(),
            },
            drawn.iter().map(|r| r.roll_fraction).collect(),
        ),
        residual: study_of(
            nominal.residual,
            Spread {
                mean: nominal.residual,
                std: mean_square_residual.sqrt(),
            },
            drawn.iter().map(|r| r.residual).collect(),
        ),
        tolerances,
    })
}

/// Both bodies' inertia positive definite, with moments some rigid body has (Eq. 19).
fn physical(design: &GammaDesign) -> bool {
    [&design.base.powertrain, &design.base.frame]
        .iter()
        .all(|b| b.inertia_kg_m2.cholesky().is_some() && b.prism_lengths_m().is_some())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_match_whole_names() {
        assert!(matches("gy_m*", "gy_m3"));
        assert!(matches("k*_m*", "kz_m2_n_per_m"));
        assert!(!matches("k*_m*", "kz_b2_n_per_m"));
        assert!(matches("gy_m3", "gy_m3"));
        assert!(!matches("gy_m", "gy_m3"));
        assert!(!matches("*_b*", "gy_m3"));
        assert!(!matches("k*_m*", "kx_b1_n_per_m"));
        assert!(matches("k*_b*_n_per_m", "kx_b1_n_per_m"));
        assert!(matches("i*1_kg_m2", "ixy1_kg_m2"));
        assert!(!matches("i*1", "ixy2_kg_m2"));
        assert!(matches("r*_g1g2", "rz_g1g2_m"));
        assert!(matches("ry_g1g2_m", "ry_g1g2_m"));
        assert!(!matches("r*_g1g2", "kz_m2_n_per_m"));
    }

    #[test]
    fn specs_read_plus_minus_in_both_spellings_and_percent() {
        let a: ToleranceSpec = "gy_m*=±0.005".parse().unwrap();
        let b: ToleranceSpec = "gy_m*=+-0.005".parse().unwrap();
        assert_eq!(a, b);
        assert_eq!(a.half_width, HalfWidth::Absolute(0.005));
        let c: ToleranceSpec = "k*_m*=±10%".parse().unwrap();
        assert_eq!(c.half_width, HalfWidth::Relative(0.1));
        for bad in [
            "gy_m3",
            "gy_m3=0.1",
            "gy_m3=±",
            "gy_m3=±-1",
            "gy_m3=±nan",
            "=±1",
        ] {
            assert!(bad.parse::<ToleranceSpec>().is_err(), "{bad}");
        }
    }
}
