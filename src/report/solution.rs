//! A design solution as reported by `example N` and `solve`: the JSON contract of the README and
//! a table like the paper's Table 3 (γ in Γ_TRA and the inertial γ' per mount, Ω_TRA).

use serde::Serialize;

use crate::design::numeric::{Selection, Solution};
use crate::design::parameters::{GammaDesign, MountSet, Unknown};
use crate::design::solver::Solved;
use crate::model::Axis;
use crate::transform::TraFrame;

use super::error::ReportError;
use super::finite;
use super::ordered::OrderedMap;
use super::table::{Table, fixed};

/// Which path solved a selection: the `backend`, `cross_check` and `kernel_skipped` of the JSON
/// contract, all null where nothing was solved (Example I).
#[derive(Debug, Clone, Default, Serialize)]
pub struct SolvedBy {
    /// The kernel's name, or "numeric".
    pub backend: Option<&'static str>,
    /// With a kernel: the largest relative difference from the numeric solver's roots.
    pub cross_check: Option<f64>,
    /// Why a kernel generated for this selection was not used.
    pub kernel_skipped: Option<String>,
    /// Roots found but not reported as designs.
    pub discarded_roots: Option<DiscardedReport>,
}

#[derive(Debug, Clone, Serialize)]
pub struct DiscardedReport {
    pub complex: usize,
    /// Real roots with λ_TRA ≤ 0.
    pub non_positive: usize,
}

impl SolvedBy {
    pub fn of(solved: &Solved) -> Self {
        Self {
            backend: Some(solved.backend.name()),
            cross_check: solved.cross_check,
            kernel_skipped: solved.kernel_skipped.as_ref().map(|e| e.to_string()),
            discarded_roots: Some(DiscardedReport {
                complex: solved.discarded.complex,
                non_positive: solved.discarded.non_positive,
            }),
        }
    }

    /// One line for the tables.
    pub fn render(&self) -> String {
        let mut out = match (self.backend, self.cross_check) {
            (Some(kernel), Some(d)) => {
                format!("Solved by kernel {kernel}; the numeric solver agrees to {d:.1e}\n")
            }
            (Some(_), None) => "Solved by the numeric solver\n".to_string(),
            (None, _) => String::new(),
        };
        if let Some(reason) = &self.kernel_skipped {
            out.push_str(&format!("(kernel not used: {reason})\n"));
        }
        if let Some(d) = &self.discarded_roots
            && d.complex + d.non_positive > 0
        {
            out.push_str(&format!(
                "(no design from {} complex root(s) and {} with λ_TRA ≤ 0)\n",
                d.complex, d.non_positive
            ));
        }
        out
    }
}

/// One list per axis, one entry per mount.
#[derive(Debug, Clone, Serialize)]
pub struct PerAxis<T> {
    pub x: Vec<T>,
    pub y: Vec<T>,
    pub z: Vec<T>,
}

impl<T: Copy> PerAxis<T> {
    pub fn from_mounts(mounts: &[[T; 3]]) -> Self {
        let axis = |a: Axis| mounts.iter().map(|m| m[a.index()]).collect();
        Self {
            x: axis(Axis::X),
            y: axis(Axis::Y),
            z: axis(Axis::Z),
        }
    }

    fn axis(&self, a: Axis) -> &[T] {
        match a {
            Axis::X => &self.x,
            Axis::Y => &self.y,
            Axis::Z => &self.z,
        }
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct SolutionReport {
    pub omega_hz: f64,
    /// λ_TRA in rad²/s².
    pub lambda_rad2_per_s2: f64,
    /// γ of every mount of the solved set (powertrain, or frame for the frame condition), Γ_TRA.
    pub gamma_tra: PerAxis<f64>,
    /// The paper's inertial ratios γ'; null where the reference has no component on that axis.
    pub gamma_inertial: PerAxis<Option<f64>>,
    /// The mount locations in metres, Γ_TRA (Eq. 25): r_g1,mi from the powertrain c.g. for
    /// powertrain mounts, r_g2,bi from the frame c.g. for frame mounts.
    pub positions_tra_m: PerAxis<f64>,
    /// The same locations in the inertial axes Γ' (ℜ'ᵀ r).
    pub positions_inertial_m: PerAxis<f64>,
    pub max_residual: f64,
    /// K_g1 e4 − λ M_g1 e4 (16a) on the assembled model, Γ_TRA: N/rad (rows 1–3), N·m/rad (4–6).
    pub residual_16a: [f64; 6],
    /// K_g2,g1 e4 (16b) on the assembled model: what the roll puts on the frame.
    pub residual_16b: [f64; 6],
    pub rank: usize,
    pub nullity: usize,
    /// J = ½ψᵀψ (least squares only).
    pub objective: Option<f64>,
    /// The solved parameters and their values.
    pub solved: OrderedMap<f64>,
    /// Directions in the solved parameters (same order) along which the design is not determined.
    pub null_space: Vec<Vec<f64>>,
    /// Solved parameters outside `--bounds`; null when no bounds were given.
    pub outside_bounds: Option<Vec<String>>,
}

/// The mount set whose γ a selection changes (the set of its first solved parameter).
pub fn solved_set(selection: &Selection) -> MountSet {
    selection
        .solved
        .first()
        .map_or(MountSet::Powertrain, |p| p.mount().0)
}

pub fn report(
    origin: &str,
    selection: &Selection,
    solution: &Solution,
    bounds: Option<(f64, f64)>,
) -> Result<SolutionReport, ReportError> {
    let set = solved_set(selection);
    let design = &solution.design;
    let gammas: Vec<[f64; 3]> = design
        .gammas(set)
        .iter()
        .map(|g| [g[0], g[1], g[2]])
        .collect();
    for (i, g) in gammas.iter().enumerate() {
        finite::check_all(origin, |k| format!("γ of mount {} axis {k}", i + 1), g)?;
    }
    let inertial = design.gamma_inertial(set);
    for (i, g) in inertial.iter().enumerate() {
        finite::check_all(
            origin,
            |k| format!("γ' of mount {} axis {k}", i + 1),
            g.iter().flatten(),
        )?;
    }
    let (positions_tra, positions_inertial) = positions(design, set);
    for (i, (t, r)) in positions_tra.iter().zip(&positions_inertial).enumerate() {
        finite::check_all(
            origin,
            |k| format!("position of mount {} axis {k}", i + 1),
            t.iter().chain(r),
        )?;
    }
    let lambda = finite::check(origin, || "λ_TRA".into(), solution.lambda)?;
    let omega_hz = finite::check(origin, || "Ω_TRA".into(), solution.omega_hz())?;
    let max_residual = finite::check(origin, || "residual".into(), solution.max_residual)?;
    if let Some(j) = solution.objective {
        finite::check(origin, || "J".into(), j)?;
    }
    finite::check_all(origin, |i| format!("solved γ {i}"), &solution.solved)?;
    let (r16a, r16b) = solution.residuals_16();
    finite::check_all(origin, |i| format!("residual (16a)[{i}]"), r16a.iter())?;
    finite::check_all(origin, |i| format!("residual (16b)[{i}]"), r16b.iter())?;
    let names: Vec<String> = selection.solved.iter().map(|p| p.to_string()).collect();
    let outside_bounds = bounds.map(|b| {
        solution
            .outside_bounds(selection, b)
            .iter()
            .map(|p| p.to_string())
            .collect()
    });
    Ok(SolutionReport {
        omega_hz,
        lambda_rad2_per_s2: lambda,
        gamma_tra: PerAxis::from_mounts(&gammas),
        gamma_inertial: PerAxis::from_mounts(&inertial),
        positions_tra_m: PerAxis::from_mounts(&positions_tra),
        positions_inertial_m: PerAxis::from_mounts(&positions_inertial),
        max_residual,
        residual_16a: r16a.into(),
        residual_16b: r16b.into(),
        rank: solution.rank,
        nullity: solution.nullity,
        objective: solution.objective,
        solved: OrderedMap(names.into_iter().zip(solution.solved.clone()).collect()),
        null_space: solution.null_space.clone(),
        outside_bounds,
    })
}

/// Every mount of `set` in metres: (Γ_TRA, inertial axes).
fn positions(design: &GammaDesign, set: MountSet) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let tra = TraFrame::from_inertia(&design.base.powertrain.inertia_kg_m2, design.base.y_axis);
    (0..design.gammas(set).len())
        .map(|i| {
            let r = design.position_tra(set, i);
            let inertial: [f64; 3] = tra.vector_to_inertial(&r).into();
            (<[f64; 3]>::from(r), inertial)
        })
        .unzip()
}

/// The locations of a design that was not solved (Example I), in the same layout.
pub fn layout_table(design: &GammaDesign, set: MountSet) -> String {
    let gammas: Vec<[f64; 3]> = design
        .gammas(set)
        .iter()
        .map(|g| [g[0], g[1], g[2]])
        .collect();
    gamma_table(
        &PerAxis::from_mounts(&gammas),
        &PerAxis::from_mounts(&design.gamma_inertial(set)),
        &[],
        set,
    )
}

fn gamma_table(
    tra: &PerAxis<f64>,
    inertial: &PerAxis<Option<f64>>,
    solved: &[String],
    set: MountSet,
) -> String {
    let count = tra.x.len();
    let tag = match set {
        MountSet::Powertrain => 'm',
        MountSet::Frame => 'b',
    };
    let mut t = Table::new(
        ["".to_string()]
            .into_iter()
            .chain((1..=count).map(|i| format!("i={i}"))),
    );
    for axis in Axis::ALL {
        t.row([format!("γ{axis}_{tag}i (Γ_TRA)")].into_iter().chain(
            tra.axis(axis).iter().enumerate().map(|(i, v)| {
                let mark = if solved.contains(&format!("g{axis}_{tag}{}", i + 1)) {
                    "*"
                } else {
                    ""
                };
                format!("{mark}{}", fixed(*v, 3))
            }),
        ));
    }
    for axis in Axis::ALL {
        t.row(
            [format!("γ'{axis}_{tag}i (inertial)")].into_iter().chain(
                inertial
                    .axis(axis)
                    .iter()
                    .map(|v| v.map_or("–".to_string(), |v| fixed(v, 3))),
            ),
        );
    }
    t.to_string()
}

/// Every root, ascending, each with its Table-3-like block; `*` marks the solved γ.
pub fn render(solutions: &[SolutionReport], set: MountSet) -> String {
    let mut out = String::new();
    let count = solutions.len();
    for (i, s) in solutions.iter().enumerate() {
        let lowest = if i == 0 && count > 1 { " (lowest)" } else { "" };
        out.push_str(&format!(
            "Root {} of {count}{lowest}: Ω_TRA = {} Hz, λ_TRA = {:.6e} rad²/s², max residual {:.1e}, \
             rank {}, nullity {}",
            i + 1,
            fixed(s.omega_hz, 3),
            s.lambda_rad2_per_s2,
            s.max_residual,
            s.rank,
            s.nullity
        ));
        if let Some(j) = s.objective {
            out.push_str(&format!(", J = {j:.6e}"));
        }
        out.push('\n');
        if let Some(outside) = &s.outside_bounds
            && !outside.is_empty()
        {
            out.push_str(&format!("  outside --bounds: {}\n", outside.join(", ")));
        }
        let solved: Vec<String> = s.solved.0.iter().map(|(n, _)| n.clone()).collect();
        out.push_str(&gamma_table(&s.gamma_tra, &s.gamma_inertial, &solved, set));
        let stiffness: Vec<String> = s
            .solved
            .0
            .iter()
            .filter(|(n, _)| matches!(n.parse::<Unknown>(), Ok(Unknown::Stiffness(_))))
            .map(|(n, v)| format!("{n} = {v:.6e}"))
            .collect();
        if !stiffness.is_empty() {
            out.push_str(&format!("  solved stiffness: {}\n", stiffness.join(", ")));
        }
        for (k, v) in s.null_space.iter().enumerate() {
            let text: Vec<String> = v.iter().map(|c| fixed(*c, 4)).collect();
            out.push_str(&format!(
                "  null-space direction {} in ({}): [{}]\n",
                k + 1,
                solved.join(", "),
                text.join(", ")
            ));
        }
        out.push('\n');
    }
    if let Some(s) = solutions
        .iter()
        .find(|s| s.objective.is_some() && s.nullity > 0)
    {
        out.push_str(&format!(
            "Other members of the family: `solve … --family c1,…,c{}`, one coefficient per \
             null-space direction\n",
            s.nullity
        ));
    }
    out
}
