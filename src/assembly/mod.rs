//! The coupled 12-DOF model in Γ_TRA: Eqs. (6)–(15).
//!
//! Every stiffness block comes from one formula, [I E_a]ᵀ K_mi [I E_b]: the mount force on body a
//! due to the motion of body b at the mount's elastic centre. With a = b it is Eqs. (9), (11),
//! (12); with a = g1, b = g2 it is the coupling block of Eq. (14). A wheel suspension (Courteille
//! et al. 2005, Eq. 9) is a grounded frame spring of the same form, and its dampers give a damping
//! block of that form too.

mod mount;

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3};

pub use mount::{mount_stiffness_tra, skew};

use crate::model::{PowertrainMount, RigidBody, System};
use crate::transform::TraFrame;

pub type Matrix12 = SMatrix<f64, 12, 12>;

/// Writes the DOF names of q from one list, so that one body's and the coupled system's cannot
/// disagree.
macro_rules! dof_names {
    ($($name:literal),+) => {
        /// The components of one body's q = {ε, θ} in Γ_TRA, in order (Section 3.1):
        /// translations (m), then rotations (rad).
        pub const DOF_NAMES: [&str; 6] = [$($name),+];
        /// The components of q = {q_g1, q_g2}: the powertrain's (`g1.`), then the frame's (`g2.`).
        pub const COUPLED_DOF_LABELS: [&str; 12] =
            [$(concat!("g1.", $name)),+, $(concat!("g2.", $name)),+];
    };
}
dof_names!("eps_x", "eps_y", "eps_z", "theta_x", "theta_y", "theta_z");

/// The SI unit of each of [`DOF_NAMES`], as output columns and JSON keys append it.
pub const DOF_SI_UNITS: [&str; 6] = ["m", "m", "m", "rad", "rad", "rad"];

/// A powertrain mount in Γ_TRA, located from both bodies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedMount {
    /// K_mi of Eq. (5)/(24).
    pub k_tra_n_per_m: Matrix3<f64>,
    /// r_g1,mi: powertrain c.g. to the elastic centre.
    pub r_g1_m: Vector3<f64>,
    /// r_g2,mi: frame c.g. to the elastic centre.
    pub r_g2_m: Vector3<f64>,
}

/// A frame mount in Γ_TRA.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedFrameMount {
    /// K_bi = ℜ''_bi K''_bi ℜ''_biᵀ.
    pub k_tra_n_per_m: Matrix3<f64>,
    /// r_g2,bi: frame c.g. to the elastic centre.
    pub r_g2_m: Vector3<f64>,
}

/// A wheel suspension in Γ_TRA.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedSuspension {
    /// K_sk = ℜ' diag(k') ℜ'ᵀ.
    pub k_tra_n_per_m: Matrix3<f64>,
    /// C_sk = ℜ' diag(c') ℜ'ᵀ.
    pub c_tra_n_s_per_m: Matrix3<f64>,
    /// r_g2,sk: frame c.g. to the spring point.
    pub r_g2_m: Vector3<f64>,
}

/// The model located in Γ_TRA: the frame (Eq. 3), each mount's and wheel's K and position (Eqs.
/// 5, 24), the body inertias and K_g2,m (Eq. 11); everything a kernel takes as input, without the
/// 12-DOF matrices of Eq. (15), which cost most of an assembly.
#[derive(Debug, Clone, PartialEq)]
pub struct Located {
    pub tra: TraFrame,
    /// r_g1,g2 in Γ_TRA.
    pub r_g1_g2_m: Vector3<f64>,
    pub mounts: Vec<ResolvedMount>,
    pub frame_mounts: Vec<ResolvedFrameMount>,
    pub suspension: Vec<ResolvedSuspension>,
    /// M_g1 = Π' M'_g1 Π'ᵀ.
    pub m_g1: Matrix6<f64>,
    /// M_g2 = Π' M'_g2 Π'ᵀ (Γ'_g2 is parallel to Γ'_g1).
    pub m_g2: Matrix6<f64>,
    /// K_g2,m, Eq. (11).
    pub k_g2_m: Matrix6<f64>,
}

/// The system matrices of Eq. (15) and the blocks they are built from, all in Γ_TRA.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembled {
    pub tra: TraFrame,
    /// r_g1,g2 in Γ_TRA.
    pub r_g1_g2_m: Vector3<f64>,
    pub mounts: Vec<ResolvedMount>,
    pub frame_mounts: Vec<ResolvedFrameMount>,
    pub suspension: Vec<ResolvedSuspension>,
    /// M_g1 = Π' M'_g1 Π'ᵀ.
    pub m_g1: Matrix6<f64>,
    /// M_g2 = Π' M'_g2 Π'ᵀ (Γ'_g2 is parallel to Γ'_g1).
    pub m_g2: Matrix6<f64>,
    /// K_g1, Eq. (9).
    pub k_g1: Matrix6<f64>,
    /// K_g2,m, Eq. (11).
    pub k_g2_m: Matrix6<f64>,
    /// K_g2,b, Eq. (12).
    pub k_g2_b: Matrix6<f64>,
    /// K_g2,s = Σ [I E_sk]ᵀ K_sk [I E_sk]: the wheel springs (Courteille Eq. 9, in the form of Eq. 12).
    pub k_g2_s: Matrix6<f64>,
    /// C_g2,s = Σ [I E_sk]ᵀ C_sk [I E_sk]: the wheel dampers, acting on the frame only.
    pub c_g2_s: Matrix6<f64>,
    /// K_g1,g2, Eq. (14); K_g2,g1 = K_g1,g2ᵀ.
    pub k_g1_g2: Matrix6<f64>,
    /// M, Eq. (15b).
    pub m: Matrix12,
    /// K, Eq. (15c).
    pub k: Matrix12,
    /// C = μ1 M + μ2 K + diag(0, C_g2,s): Eq. (15a) plus the discrete suspension dampers
    /// (Courteille Eq. 11). Not proportional to M and K once a damper is present.
    pub c: Matrix12,
    /// Structural loss factor η: the stiffness is K(1 + iη) in a harmonic response.
    pub loss_factor: Option<f64>,
}

impl Assembled {
    /// K_g2 = K_g2,m + K_g2,b + K_g2,s: the frame's stiffness with the powertrain held still
    /// (Eq. 13, with the suspension as further grounded springs).
    pub fn k_g2(&self) -> Matrix6<f64> {
        self.k_g2_m + self.k_g2_b + self.k_g2_s
    }
}

/// Why a `System` cannot be assembled.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AssemblyError {
    #[error(
        "powertrain mount {index}: no location given (needs a position from the powertrain, the frame, or both)"
    )]
    UnlocatedMount { index: usize },
}

/// Assembles Eqs. (6)–(15).
///
/// # Panics
/// If a powertrain mount has no location; a validated `System` always has one. Use
/// [`try_assemble`] for unvalidated input.
pub fn assemble(system: &System) -> Assembled {
    match try_assemble(system) {
        Ok(assembled) => assembled,
        Err(e) => panic!("assemble needs a validated System: {e}"),
    }
}

/// [`try_locate`] for a validated `System`.
///
/// # Panics
/// If a powertrain mount has no location; a validated `System` always has one.
pub fn locate(system: &System) -> Located {
    match try_locate(system) {
        Ok(located) => located,
        Err(e) => panic!("locate needs a validated System: {e}"),
    }
}

/// Assembles Eqs. (6)–(15), reporting a mount that cannot be located.
pub fn try_assemble(system: &System) -> Result<Assembled, AssemblyError> {
    let Located {
        tra,
        r_g1_g2_m,
        mounts,
        frame_mounts,
        suspension,
        m_g1,
        m_g2,
        k_g2_m,
    } = try_locate(system)?;
    let k_g1 = sum_blocks(
        mounts
            .iter()
            .map(|m| mount_block(&m.k_tra_n_per_m, &m.r_g1_m, &m.r_g1_m)),
    );
    let k_g2_b = sum_blocks(
        frame_mounts
            .iter()
            .map(|b| mount_block(&b.k_tra_n_per_m, &b.r_g2_m, &b.r_g2_m)),
    );
    let k_g2_s = sum_blocks(
        suspension
            .iter()
            .map(|s| mount_block(&s.k_tra_n_per_m, &s.r_g2_m, &s.r_g2_m)),
    );
    let c_g2_s = sum_blocks(
        suspension
            .iter()
            .map(|s| mount_block(&s.c_tra_n_s_per_m, &s.r_g2_m, &s.r_g2_m)),
    );
    let k_g1_g2 = sum_blocks(
        mounts
            .iter()
            .map(|m| mount_block(&m.k_tra_n_per_m, &m.r_g1_m, &m.r_g2_m)),
    );

    let m = block_2x2(&m_g1, &Matrix6::zeros(), &Matrix6::zeros(), &m_g2);
    let k = block_2x2(
        &k_g1,
        &(-k_g1_g2),
        &(-k_g1_g2.transpose()),
        &(k_g2_m + k_g2_b + k_g2_s),
    );
    let zero = Matrix6::zeros();
    let c = m * system.damping.mu1_per_s
        + k * system.damping.mu2_s
        + block_2x2(&zero, &zero, &zero, &c_g2_s);

    Ok(Assembled {
        tra,
        r_g1_g2_m,
        mounts,
        frame_mounts,
        suspension,
        m_g1,
        m_g2,
        k_g1,
        k_g2_m,
        k_g2_b,
        k_g2_s,
        c_g2_s,
        k_g1_g2,
        m,
        k,
        c,
        loss_factor: system.damping.loss_factor,
    })
}

/// Locates the model in Γ_TRA (the first stage of [`try_assemble`]), reporting a mount that
/// cannot be located.
pub fn try_locate(system: &System) -> Result<Located, AssemblyError> {
    let tra = TraFrame::from_inertia(&system.powertrain.inertia_kg_m2, system.y_axis);
    let r_g1_g2_m = tra.position_in_tra(&system.r_g1_g2);
    let mounts = system
        .powertrain_mounts
        .iter()
        .enumerate()
        .map(|(index, mount)| {
            resolve_mount(mount, &tra, &r_g1_g2_m).ok_or(AssemblyError::UnlocatedMount { index })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let frame_mounts: Vec<ResolvedFrameMount> = system
        .frame_mounts
        .iter()
        .map(|mount| ResolvedFrameMount {
            k_tra_n_per_m: mount_stiffness_tra(&mount.element, &tra),
            r_g2_m: tra.position_in_tra(&mount.from_frame),
        })
        .collect();
    let suspension: Vec<ResolvedSuspension> = system
        .suspension
        .iter()
        .map(|wheel| ResolvedSuspension {
            k_tra_n_per_m: mount::along_inertial_axes_tra(&wheel.stiffness_n_per_m, &tra),
            c_tra_n_s_per_m: mount::along_inertial_axes_tra(&wheel.damping_n_s_per_m, &tra),
            r_g2_m: tra.position_in_tra(&wheel.from_frame),
        })
        .collect();

    let m_g1 = body_inertia_tra(&system.powertrain, &tra);
    let m_g2 = body_inertia_tra(&system.frame, &tra);
    let k_g2_m = sum_blocks(
        mounts
            .iter()
            .map(|m| mount_block(&m.k_tra_n_per_m, &m.r_g2_m, &m.r_g2_m)),
    );
    Ok(Located {
        tra,
        r_g1_g2_m,
        mounts,
        frame_mounts,
        suspension,
        m_g1,
        m_g2,
        k_g2_m,
    })
}

/// Locates a powertrain mount from both bodies; a missing side follows from Eq. (20),
/// r_g2,mi = r_g1,mi − r_g1,g2. When both are given they are used as given (the Fig. 2 case).
fn resolve_mount(
    mount: &PowertrainMount,
    tra: &TraFrame,
    r_g1_g2_m: &Vector3<f64>,
) -> Option<ResolvedMount> {
    let from_g1 = mount.from_powertrain.map(|p| tra.position_in_tra(&p));
    let from_g2 = mount.from_frame.map(|p| tra.position_in_tra(&p));
    let (r_g1_m, r_g2_m) = match (from_g1, from_g2) {
        (Some(r1), Some(r2)) => (r1, r2),
        (Some(r1), None) => (r1, r1 - r_g1_g2_m),
        (None, Some(r2)) => (r2 + r_g1_g2_m, r2),
        (None, None) => return None,
    };
    Some(ResolvedMount {
        k_tra_n_per_m: mount_stiffness_tra(&mount.element, tra),
        r_g1_m,
        r_g2_m,
    })
}

/// M_gj = Π' diag(m I, M'θ) Π'ᵀ; the translational block m I is unchanged by the rotation.
fn body_inertia_tra(body: &RigidBody, tra: &TraFrame) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * body.mass_kg));
    m.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&tra.inertia_to_tra(&body.inertia_kg_m2));
    m
}

/// [I E_a]ᵀ K [I E_b] = [[K, K E_b], [(K E_a)ᵀ, E_aᵀ K E_b]] (Eqs. 9, 11, 12, 14).
fn mount_block(k: &Matrix3<f64>, r_a: &Vector3<f64>, r_b: &Vector3<f64>) -> Matrix6<f64> {
    mount::point_kinematics(r_a).transpose() * k * mount::point_kinematics(r_b)
}

fn sum_blocks(blocks: impl Iterator<Item = Matrix6<f64>>) -> Matrix6<f64> {
    blocks.fold(Matrix6::zeros(), |total, block| total + block)
}

fn block_2x2(
    a11: &Matrix6<f64>,
    a12: &Matrix6<f64>,
    a21: &Matrix6<f64>,
    a22: &Matrix6<f64>,
) -> Matrix12 {
    let mut a = Matrix12::zeros();
    a.fixed_view_mut::<6, 6>(0, 0).copy_from(a11);
    a.fixed_view_mut::<6, 6>(0, 6).copy_from(a12);
    a.fixed_view_mut::<6, 6>(6, 0).copy_from(a21);
    a.fixed_view_mut::<6, 6>(6, 6).copy_from(a22);
    a
}
