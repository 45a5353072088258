//! The design problems of Sections 5–6 as lists of derived equations: condition (i) for the
//! powertrain mounts (Example II) and the decoupled-frame conditions (31a–e) for the frame
//! mounts (Example IV).

use symbolica::prelude::*;

use crate::closed_form::Equation;
use crate::conditions::{condition_i, in_mounting_plane};
use crate::dense::Dense;
use crate::model::{Mount, coupling_block_g1g2, q_tra, stiffness_block};
use crate::symbols::{Axis, Body, MountSet, coupling_column_name, position_name, var};

/// Orientation of the mounts' principal axes relative to Γ_TRA.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Plane {
    /// x'' ∥ x (Section 5.1): k_xy = k_xz = 0.
    #[default]
    Mounting,
    /// Fully populated K_mi.
    General,
}

/// A set of conditions on one body's mounts, with the rows that drop out explained.
#[derive(Debug, Clone)]
pub struct ConditionSystem {
    pub set: MountSet,
    pub mounts: Vec<Mount>,
    pub equations: Vec<Equation>,
    /// Rows of the matrix condition that are identically zero and therefore not equations.
    pub null_rows: Vec<String>,
}

impl ConditionSystem {
    /// Every position symbol of the mounts, in mount-major x, y, z order.
    pub fn position_names(&self) -> Vec<String> {
        self.mounts
            .iter()
            .flat_map(|m| Axis::ALL.map(|a| position_name(a, m.set, m.index)))
            .collect()
    }
}

fn specialise(e: &Atom, mounts: &[Mount], plane: Plane) -> Atom {
    match plane {
        Plane::Mounting => in_mounting_plane(e, mounts),
        Plane::General => e.clone(),
    }
}

fn collect(rows: Vec<Atom>, labels: &[&str], set: MountSet, mounts: Vec<Mount>) -> ConditionSystem {
    let mut equations = Vec::new();
    let mut null_rows = Vec::new();
    for (row, label) in rows.into_iter().zip(labels) {
        if row.expand().is_zero() {
            null_rows.push((*label).to_string());
        } else {
            equations.push(Equation {
                label: (*label).to_string(),
                residual: row,
            });
        }
    }
    ConditionSystem {
        set,
        mounts,
        equations,
        null_rows,
    }
}

/// Condition (i), Eq. (16a), for `n` powertrain mounts: rows (17a–f).
pub fn powertrain_condition_i(n: usize, plane: Plane) -> ConditionSystem {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, n);
    let rows = condition_i(&mounts, Body::Powertrain)
        .iter()
        .map(|e| specialise(e, &mounts, plane))
        .collect();
    collect(
        rows,
        &["(17a)", "(17b)", "(17c)", "(17d)", "(17e)", "(17f)"],
        MountSet::Powertrain,
        mounts,
    )
}

/// The reading of the frame condition (31a–e).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameReading {
    /// (K_g2,b + K_g2,m) q_TRA = λ M_g2 q_TRA: the frame rolling about the TRA on all its mounts.
    Derived,
    /// The same rows with the translational ones taking the powertrain mounts' part from the
    /// coupling stiffness −K_g1,g2 of Eq. (14) instead of K_g2,m (see [`coupling_against_known`]).
    CouplingTranslation,
}

/// The decoupled-frame TRA condition of Section 6.2 for `n` frame mounts:
/// (K_g2,b + K_g2,m) q_TRA = λ M_g2 q_TRA with the column K_g2,m q_TRA known, Eqs. (31a–e).
/// Row 1 reads 0 = K_g2,m(1,4), which vanishes when the powertrain mounts lie in the mounting
/// plane (see [`coupling_column_row1`]).
pub fn frame_condition(n: usize, plane: Plane) -> ConditionSystem {
    frame_condition_read(n, plane, FrameReading::Derived)
}

/// [`frame_condition`] in either reading. In the coupling-translation reading, rows 2–3 carry
/// the rows of −K_g1,g2 q_TRA written in the known symbols `kn4_g2m` with the sign the block
/// formulas give them ([`coupling_against_known`]), rows 4–6 the column K_g2,m q_TRA unchanged.
pub fn frame_condition_read(n: usize, plane: Plane, reading: FrameReading) -> ConditionSystem {
    let mounts = Mount::symbolic_set(MountSet::Frame, n);
    let signs = match reading {
        FrameReading::Derived => [1; 6],
        FrameReading::CouplingTranslation => translational_signs(),
    };
    let known: Vec<Atom> = (2..=6)
        .map(|r| var(&coupling_column_name(r)) * Atom::num(signs[r - 1]))
        .collect();
    let rows = condition_i(&mounts, Body::Frame)
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let e = specialise(e, &mounts, plane);
            if i == 0 {
                e
            } else {
                (&e + &known[i - 1]).expand()
            }
        })
        .collect();
    collect(
        rows,
        &["(31) row 1", "(31a)", "(31b)", "(31c)", "(31d)", "(31e)"],
        MountSet::Frame,
        mounts,
    )
}

/// The row signs of the coupling-translation reading: the translational rows (1–3) take the
/// sign of −K_g1,g2 q_TRA against K_g2,m q_TRA, the rotational rows (4–6) keep K_g2,m q_TRA.
fn translational_signs() -> [i64; 6] {
    let found = coupling_against_known(1);
    std::array::from_fn(|row| {
        if row < 3 {
            found[row].expect("rows 1–3 of −K_g1,g2 q_TRA are ± those of K_g2,m q_TRA")
        } else {
            1
        }
    })
}

/// The coupling stiffness −K_g1,g2 q_TRA (Eq. 14) against the column K_g2,m q_TRA (Eq. 11), row
/// by row, for `n` fully populated powertrain mounts with r_g1,mi and r_g2,mi independent:
/// `Some(s)` when the row equals s × the row of K_g2,m q_TRA identically (s = ±1), `None` when
/// it depends on r_g1,mi (the rotational rows).
pub fn coupling_against_known(n: usize) -> [Option<i64>; 6] {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, n);
    let (coupling, known) =
        mounts
            .iter()
            .fold((Dense::zeros(6, 1), Dense::zeros(6, 1)), |(c, k), m| {
                let r_g2 = m.frame_side_position();
                let block = coupling_block_g1g2(&m.stiffness, &m.position, &r_g2);
                (
                    &c - &(&block * &q_tra()),
                    &k + &(&stiffness_block(&m.stiffness, &r_g2) * &q_tra()),
                )
            });
    std::array::from_fn(|row| {
        let (c, k) = (coupling.at(row, 0), known.at(row, 0));
        [1, -1]
            .into_iter()
            .find(|&s| (c - &(k * Atom::num(s))).expand().is_zero())
    })
}

/// Row 1 of K_g2,m q_TRA (Eq. 11) for `n` powertrain mounts in the mounting plane, with r_g2,mi
/// as symbols: it expands to zero, which is why (31) has no row-1 equation.
pub fn coupling_column_row1(n: usize) -> Atom {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, n);
    let row1 = mounts.iter().fold(Atom::num(0), |acc, m| {
        let col = &stiffness_block(&m.stiffness, &m.frame_side_position()) * &q_tra();
        acc + col.at(0, 0)
    });
    in_mounting_plane(&row1, &mounts)
}
