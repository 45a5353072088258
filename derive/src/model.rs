//! The matrix model of Sections 3.1–3.2: mount stiffness in Γ_TRA, the skew matrix E (Eq. 8),
//! the per-mount blocks of K_g1 (Eq. 9) and of K_g2,g1 (Eq. 14, transposed), and the inertia
//! matrix in the Eq. (2b) layout.

use symbolica::prelude::*;

use crate::dense::Dense;
use crate::symbols::{
    Axis, Body, InertiaEntry, MountSet, frame_side_position_name, inertia_name, position_name,
    stiffness_name, var,
};

/// A mount as the model sees it: a symmetric stiffness K in Γ_TRA and the position of its
/// elastic centre from the c.g. of the body it supports.
#[derive(Debug, Clone)]
pub struct Mount {
    pub set: MountSet,
    /// 1-based, as in the paper.
    pub index: usize,
    /// K_mi (or K_bi) in Γ_TRA, fully populated and symmetric.
    pub stiffness: Dense,
    /// r_g1,mi (or r_g2,bi) in Γ_TRA.
    pub position: [Atom; 3],
}

impl Mount {
    /// Mount `index` of `set` with six independent stiffness symbols and three position symbols.
    pub fn symbolic(set: MountSet, index: usize) -> Self {
        let k = |e: &str| var(&stiffness_name(e, set, index));
        let (kxx, kyy, kzz, kxy, kxz, kyz) =
            (k("kxx"), k("kyy"), k("kzz"), k("kxy"), k("kxz"), k("kyz"));
        let rows = [
            [kxx, kxy.clone(), kxz.clone()],
            [kxy, kyy, kyz.clone()],
            [kxz, kyz, kzz],
        ];
        Self {
            set,
            index,
            stiffness: Dense::from_fn(3, 3, |i, j| rows[i][j].clone()),
            position: Axis::ALL.map(|a| var(&position_name(a, set, index))),
        }
    }

    /// The set of `n` symbolic mounts m1…mn (or b1…bn).
    pub fn symbolic_set(set: MountSet, n: usize) -> Vec<Self> {
        (1..=n).map(|i| Self::symbolic(set, i)).collect()
    }

    /// r_g2,mi as independent symbols, before the compatibility condition (20) ties it to r_g1,mi.
    pub fn frame_side_position(&self) -> [Atom; 3] {
        Axis::ALL.map(|a| var(&frame_side_position_name(a, self.index)))
    }
}

/// E_g1,mi of Eq. (8), the skew matrix with E^T v = r × v.
pub fn skew(r: &[Atom; 3]) -> Dense {
    let [rx, ry, rz] = r;
    let zero = Atom::num(0);
    let rows = [
        [zero.clone(), rz.clone(), -ry],
        [-rz, zero.clone(), rx.clone()],
        [ry.clone(), -rx, zero],
    ];
    Dense::from_fn(3, 3, |i, j| rows[i][j].clone())
}

/// The contribution K_g1,mi of one mount to K_g1, Eq. (9):
/// [[K, K E], [(K E)^T, E^T K E]].
pub fn stiffness_block(k: &Dense, r: &[Atom; 3]) -> Dense {
    let e = skew(r);
    let ke = k * &e;
    Dense::blocks(k, &ke, &ke.transpose(), &(&e.transpose() * &ke))
}

/// The coupling block K_g1,g2,mi of one powertrain mount, Eq. (14):
/// [[K, K E_g2], [(K E_g1)^T, E_g1^T K E_g2]]. The coupled stiffness matrix carries it as
/// −K_g1,g2 (the reaction on the powertrain due to the frame motion).
pub fn coupling_block_g1g2(k: &Dense, r_g1: &[Atom; 3], r_g2: &[Atom; 3]) -> Dense {
    let e1 = skew(r_g1);
    let e2 = skew(r_g2);
    let ke1 = k * &e1;
    let ke2 = k * &e2;
    Dense::blocks(k, &ke2, &ke1.transpose(), &(&e1.transpose() * &ke2))
}

/// The contribution K_g2,g1,mi = K_g1,g2,mi^T of one powertrain mount (reciprocity, Eq. 14).
pub fn coupling_block_g2g1(k: &Dense, r_g1: &[Atom; 3], r_g2: &[Atom; 3]) -> Dense {
    coupling_block_g1g2(k, r_g1, r_g2).transpose()
}

/// The rotational inertia of a body in Γ_TRA in the Eq. (2b) layout.
pub fn inertia(body: Body) -> Dense {
    let i = |e: InertiaEntry| var(&inertia_name(e, body));
    use InertiaEntry::*;
    let rows = [
        [i(Ix), -i(Ixy), -i(Ixz)],
        [-i(Ixy), i(Iy), -i(Iyz)],
        [-i(Ixz), -i(Iyz), i(Iz)],
    ];
    Dense::from_fn(3, 3, |r, c| rows[r][c].clone())
}

/// M_gj = diag(m I, M_θ) in Γ_TRA (Section 3.1: Π' leaves m I unchanged).
pub fn mass_matrix(body: Body) -> Dense {
    let m = var(&format!("m_{}", body.tag()));
    let m_eps = Dense::from_fn(3, 3, |i, j| if i == j { m.clone() } else { Atom::num(0) });
    Dense::blocks(
        &m_eps,
        &Dense::zeros(3, 3),
        &Dense::zeros(3, 3),
        &inertia(body),
    )
}

/// q_TRA,g1 = {0 0 0 1 0 0}^T of Eq. (1): unit rotation about the TRA.
pub fn q_tra() -> Dense {
    Dense::unit(6, 3)
}
