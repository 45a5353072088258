//! What each input of a closed-form, least-squares, template or alignment kernel is: a typed
//! descriptor the derivation emits next to every input name (`KernelInfo::input_kinds`,
//! `TemplateInfo::input_kinds`, `AlignmentInfo::input_kinds`), so that a caller maps a design
//! to a kernel's inputs by matching on the quantity, never by taking the name apart.

/// A Cartesian axis of Γ_TRA.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// The letter the input names use (`ry_m2`, `kyz_m3`).
    pub const fn letter(self) -> char {
        match self {
            Axis::X => 'x',
            Axis::Y => 'y',
            Axis::Z => 'z',
        }
    }

    /// 0, 1, 2 for x, y, z.
    pub const fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// The powertrain mounts m_i (between g1 and g2) or the frame mounts b_i (g2 to ground).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MountSet {
    Powertrain,
    Frame,
}

impl MountSet {
    /// `m` or `b`, as in the paper's subscripts m_i and b_i and the input names.
    pub const fn letter(self) -> char {
        match self {
            MountSet::Powertrain => 'm',
            MountSet::Frame => 'b',
        }
    }
}

/// One of the two rigid bodies: g1 the powertrain, g2 the frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Body {
    Powertrain,
    Frame,
}

impl Body {
    /// The tag the input names use (`ix_g1`).
    pub const fn tag(self) -> &'static str {
        match self {
            Body::Powertrain => "g1",
            Body::Frame => "g2",
        }
    }
}

/// An entry of the Eq. (2b) inertia layout in Γ_TRA,
/// Θ = [[Ix, −Ixy, −Ixz], [−Ixy, Iy, −Iyz], [−Ixz, −Iyz, Iz]]: `Ixy` is −Θ[0][1].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum InertiaEntry {
    Ix,
    Iy,
    Iz,
    Ixy,
    Ixz,
    Iyz,
}

impl InertiaEntry {
    pub const ALL: [InertiaEntry; 6] = [
        InertiaEntry::Ix,
        InertiaEntry::Iy,
        InertiaEntry::Iz,
        InertiaEntry::Ixy,
        InertiaEntry::Ixz,
        InertiaEntry::Iyz,
    ];

    /// The stem the input names use (`ixy_g1`).
    pub const fn stem(self) -> &'static str {
        match self {
            InertiaEntry::Ix => "ix",
            InertiaEntry::Iy => "iy",
            InertiaEntry::Iz => "iz",
            InertiaEntry::Ixy => "ixy",
            InertiaEntry::Ixz => "ixz",
            InertiaEntry::Iyz => "iyz",
        }
    }

    /// Row and column in the rotational block Θ of the body's mass matrix.
    pub const fn position(self) -> (Axis, Axis) {
        match self {
            InertiaEntry::Ix => (Axis::X, Axis::X),
            InertiaEntry::Iy => (Axis::Y, Axis::Y),
            InertiaEntry::Iz => (Axis::Z, Axis::Z),
            InertiaEntry::Ixy => (Axis::X, Axis::Y),
            InertiaEntry::Ixz => (Axis::X, Axis::Z),
            InertiaEntry::Iyz => (Axis::Y, Axis::Z),
        }
    }
}

/// What one kernel input is. Mount numbers are 0-based (`mount: 0` is m1 or b1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum KernelInput {
    /// Entry (row, col) of K_mi (K_bi) in Γ_TRA (Eq. 5), N/m: `kyz_m3`.
    Stiffness {
        set: MountSet,
        mount: usize,
        row: Axis,
        col: Axis,
    },
    /// A fixed mount location r_g1,mi (r_g2,bi) in Γ_TRA, m: `ry_m2`.
    Position {
        set: MountSet,
        mount: usize,
        axis: Axis,
    },
    /// Metres of a solved location per unit γ (Eq. 25), m: `s_ry_m1`.
    MetresPerGamma {
        set: MountSet,
        mount: usize,
        axis: Axis,
    },
    /// An inertia entry of the Eq. (2b) layout in Γ_TRA, kg·m²: `ixy_g1`.
    Inertia { body: Body, entry: InertiaEntry },
    /// An inertia entry of M'_θ,gj in the body's own inertial coordinates Γ'_gj (Eq. 2b
    /// layout), kg·m²: `ixy_g2_inertial`, an input of the alignment kernels (30a–c).
    InertialInertia { body: Body, entry: InertiaEntry },
    /// Entry `row` (0-based) of the known column K_g2,m q_TRA (Eq. 11), column 4 of K_g2,m:
    /// N in the translational rows 0–2, N·m in the rotational rows 3–5: `k24_g2m` is row 1.
    KnownColumn { row: usize },
    /// A component of r_g1,g2 in Γ_TRA (Eq. 20), m: `rx_g1g2`.
    Offset { axis: Axis },
    /// A fixed principal stiffness k'' of a mount written in them (Eq. 5), N/m: `kx_m2`.
    PrincipalStiffness {
        set: MountSet,
        mount: usize,
        axis: Axis,
    },
    /// Entry (row, col) of ∂K_mi/∂k''_principal = ℜ e eᵀ ℜᵀ in Γ_TRA (Eq. 5), 1:
    /// `dkyz_dkx_m2`.
    PrincipalDirection {
        set: MountSet,
        mount: usize,
        row: Axis,
        col: Axis,
        principal: Axis,
    },
}

impl KernelInput {
    /// The SI unit of the input's value.
    pub const fn unit(&self) -> &'static str {
        match self {
            KernelInput::Stiffness { .. } | KernelInput::PrincipalStiffness { .. } => "N/m",
            KernelInput::Position { .. }
            | KernelInput::MetresPerGamma { .. }
            | KernelInput::Offset { .. } => "m",
            KernelInput::Inertia { .. } | KernelInput::InertialInertia { .. } => "kg·m²",
            KernelInput::KnownColumn { row } if *row < 3 => "N",
            KernelInput::KnownColumn { .. } => "N·m",
            KernelInput::PrincipalDirection { .. } => "1",
        }
    }
}
