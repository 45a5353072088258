//! Names of the symbols of the model (Sections 2–3) and helpers to create them.
//!
//! Every symbol lives in one namespace so that expressions built here, expressions typed in
//! from the paper (`printed`) and expressions parsed in tests all refer to the same symbols,
//! whatever crate creates them.

use symbolica::prelude::*;

/// Namespace of every symbol of the derivation.
pub const NAMESPACE: &str = "rollaxis";

/// The symbol `name` in [`NAMESPACE`].
pub fn sym(name: &str) -> Symbol {
    symbol!(format!("{NAMESPACE}::{name}"))
}

/// The variable `name` in [`NAMESPACE`] as an expression.
pub fn var(name: &str) -> Atom {
    Atom::var(sym(name))
}

/// Parses `text` with unqualified names resolved in [`NAMESPACE`].
pub fn parse_expr(text: &str) -> Atom {
    parse!(text, default_namespace = "rollaxis")
}

/// The eigenvalue λ_TRA of Eq. (1), in rad²/s².
pub const LAMBDA: &str = "lambda";

// The mount sets, bodies, axes and inertia entries are the registry's own descriptor types, so
// that the derivation writes them into the generated tables as they are.
pub use rollaxis_kernel_support::input::{Axis, Body, InertiaEntry, MountSet};

/// The six independent entries of a symmetric stiffness matrix K_mi, in the order used for
/// kernel inputs.
pub const STIFFNESS_ENTRIES: [&str; 6] = ["kxx", "kyy", "kzz", "kxy", "kxz", "kyz"];

/// `kyy_m2`: entry `entry` of K_mi (or K_bi) of mount `index` (1-based) in Γ_TRA.
pub fn stiffness_name(entry: &str, set: MountSet, index: usize) -> String {
    format!("{entry}_{}{index}", set.letter())
}

/// `kx_m2`: principal stiffness k''_x of mount 2 (Eq. 5), N/m; a template unknown or an input.
pub fn principal_name(axis: Axis, set: MountSet, index: usize) -> String {
    format!("k{}_{}{index}", axis.letter(), set.letter())
}

/// `dkyz_dkx_m2`: ∂(K_m2)_yz / ∂k''_x = (ℜ e_x e_xᵀ ℜᵀ)_yz, the dimensionless direction in which
/// one principal stiffness moves K_mi (Eq. 5: K_mi is linear in k'').
pub fn principal_direction_name(entry: &str, axis: Axis, set: MountSet, index: usize) -> String {
    format!("d{entry}_dk{}_{}{index}", axis.letter(), set.letter())
}

/// `ry_m2`: component of r_g1,mi (or r_g2,bi) in Γ_TRA, the kernel unknowns.
pub fn position_name(axis: Axis, set: MountSet, index: usize) -> String {
    format!("r{}_{}{index}", axis.letter(), set.letter())
}

/// `ry_m2_g2`: component of r_g2,mi, the powertrain mount seen from the frame c.g.
pub fn frame_side_position_name(axis: Axis, index: usize) -> String {
    format!("r{}_m{index}_g2", axis.letter())
}

/// `rx_g1g2`: component of r_g1,g2, from the powertrain c.g. to the frame c.g. (Eq. 20).
pub fn offset_name(axis: Axis) -> String {
    format!("r{}_g1g2", axis.letter())
}

/// Inertia entry names in the Eq. (2b) layout: `ix_g1`, …, `iyz_g1`.
pub fn inertia_name(entry: InertiaEntry, body: Body) -> String {
    format!("{}_{}", entry.stem(), body.tag())
}

/// `k24_g2m`: entry (row, 4) of K_g2,m (Eq. 11), the known input of the frame conditions (31).
pub fn coupling_column_name(row: usize) -> String {
    format!("k{row}4_g2m")
}

/// `s_ry_m2`: metres of r per unit of the design variable γ (Eq. 25), used to pick the
/// minimum-norm member of a rank-deficient least-squares solution in γ.
pub fn scale_name(position: &str) -> String {
    format!("s_{position}")
}

/// A canonical, symbol-order independent rendering of `e` without the namespace, for reports
/// and snapshots.
pub fn display(e: &Atom) -> String {
    display_as_is(&e.expand())
}

/// [`display`] without expanding first, for factored or rational forms.
pub fn display_as_is(e: &Atom) -> String {
    let raw = e
        .to_canonical_string()
        .replace(&format!("{NAMESPACE}::{{}}::"), "")
        .replace(&format!("{NAMESPACE}::"), "");
    let tidy = raw
        .replace("+-1*", "-")
        .replace("+-", "-")
        .replace("(-1*", "(-");
    match tidy.strip_prefix("-1*") {
        Some(rest) => format!("-{rest}"),
        None => tidy,
    }
}
