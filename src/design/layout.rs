//! Dimensionless mount locations γ of Eq. (25): each mount is placed relative to a reference
//! location r_0 (mount 1 of Example I) with a fixed sign pattern, so that γ = 1 everywhere puts the
//! mounts at the corners of a box around the c.g. in Γ_TRA.
//!
//! Eq. (25) states the pattern for four mounts: x positive for mounts 1, 2 and negative for 3, 4;
//! y alternating (+, −, +, −); z positive. For other mount counts the first ⌈N/2⌉ mounts take +x and
//! y keeps alternating: our extension, not the paper's.

use nalgebra::Vector3;

/// The sign pattern of Eq. (25) for mount `index` (0-based) of `count` mounts.
pub fn sign_pattern(index: usize, count: usize) -> Vector3<f64> {
    let x = if index < count.div_ceil(2) { 1.0 } else { -1.0 };
    let y = if index.is_multiple_of(2) { 1.0 } else { -1.0 };
    Vector3::new(x, y, 1.0)
}

/// Eq. (25): r_mi = s_i ⊙ γ_mi ⊙ r_0, in whatever coordinates r_0 is written.
pub fn position_from_gamma(
    reference_m: &Vector3<f64>,
    index: usize,
    count: usize,
    gamma: &Vector3<f64>,
) -> Vector3<f64> {
    sign_pattern(index, count)
        .component_mul(gamma)
        .component_mul(reference_m)
}

/// The inverse of Eq. (25): γ_mi = r_mi ⊘ (s_i ⊙ r_0). A zero reference component has no ratio:
/// that component is reported as `None`.
pub fn gamma_from_position(
    reference_m: &Vector3<f64>,
    index: usize,
    count: usize,
    r_m: &Vector3<f64>,
) -> [Option<f64>; 3] {
    let scale = sign_pattern(index, count).component_mul(reference_m);
    std::array::from_fn(|k| (scale[k] != 0.0).then(|| r_m[k] / scale[k]))
}
