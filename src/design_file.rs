//! The TOML design file: the whole `System` with units in every field name (SI), validated field
//! by field so that a bad value is reported by its path in the file and never reaches the physics.
//!
//! The embedded default is the paper's Table 1 with the Example I layout (`design_file/default.toml`).

pub mod plausible;

use std::io::Read;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use self::plausible::Range;
use crate::model::{
    Axis, Damping, FrameMount, MountElement, MountOrientation, Position, PowertrainMount,
    RigidBody, System, WheelSuspension, YAxisChoice,
};

mod write;

pub use write::to_toml;

/// The embedded default design, written out by `rollaxis design --print-default`.
pub const DEFAULT_DESIGN_TOML: &str = include_str!("design_file/default.toml");

/// Why a design file was refused. Every variant names where the problem is.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    #[error("{origin} (--design or --compare): cannot read the design file: {source}")]
    Read {
        origin: String,
        source: std::io::Error,
    },
    /// The path is no design file at all: its kind or its size.
    #[error("{origin} (--design or --compare): {reason}")]
    NotADesignFile { origin: String, reason: String },
    #[error("{origin}: {message}")]
    Syntax { origin: String, message: String },
    #[error("{origin}: field `{field}`: {reason}")]
    Invalid {
        origin: String,
        field: String,
        reason: String,
    },
}

/// A validated design: the system and the name it is shown under (legends, tables).
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    pub name: String,
    pub system: System,
}

/// A design file is a few kilobytes; anything beyond this is not one (and `/dev/zero` would
/// otherwise fill the memory).
pub const MAX_DESIGN_BYTES: u64 = 16 << 20;

/// Reads at most [`MAX_DESIGN_BYTES`] of a regular file or a pipe; anything else (a directory,
/// a device) is refused before it is read.
fn read_bounded(path: &Path, origin: &str) -> Result<String, DesignError> {
    let read_error = |source| DesignError::Read {
        origin: origin.to_string(),
        source,
    };
    let refused = |reason: String| DesignError::NotADesignFile {
        origin: origin.to_string(),
        reason,
    };
    let file = std::fs::File::open(path).map_err(read_error)?;
    let kind = file.metadata().map_err(read_error)?.file_type();
    #[cfg(unix)]
    let pipe = std::os::unix::fs::FileTypeExt::is_fifo(&kind);
    #[cfg(not(unix))]
    let pipe = false;
    if !kind.is_file() && !pipe {
        return Err(refused(
            "not a regular file or a pipe (a directory or a device is no design file)".to_string(),
        ));
    }
    let mut bytes = Vec::new();
    file.take(MAX_DESIGN_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(read_error)?;
    if bytes.len() as u64 > MAX_DESIGN_BYTES {
        return Err(refused(format!(
            "larger than {} MiB; a design file is a few kilobytes",
            MAX_DESIGN_BYTES >> 20
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        read_error(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text ({e})"),
        ))
    })
}

/// Reads and validates a design file; a file without `name` is named after its stem.
pub fn load_design(path: &Path) -> Result<Design, DesignError> {
    let origin = path.display().to_string();
    let text = read_bounded(path, &origin)?;
    let mut design = parse_design(&text, &origin)?;
    if design.name.is_empty() {
        design.name = path
            .file_stem()
            .map_or(origin, |stem| stem.to_string_lossy().into_owned());
    }
    Ok(design)
}

/// Parses and validates a design from TOML text; `origin` names it in error messages.
pub fn parse_design(toml_text: &str, origin: &str) -> Result<Design, DesignError> {
    let file: DesignFile = toml::from_str(toml_text).map_err(|e| DesignError::Syntax {
        origin: origin.to_string(),
        message: e.to_string().trim_end().to_string(),
    })?;
    let name = file.name.clone().unwrap_or_default();
    let system = file
        .into_system()
        .map_err(|Refusal { field, reason }| DesignError::Invalid {
            origin: origin.to_string(),
            field,
            reason,
        })?;
    Ok(Design { name, system })
}

/// Reads and validates a design file.
pub fn load(path: &Path) -> Result<System, DesignError> {
    load_design(path).map(|d| d.system)
}

/// Parses and validates a design from TOML text.
pub fn parse(toml_text: &str, origin: &str) -> Result<System, DesignError> {
    parse_design(toml_text, origin).map(|d| d.system)
}

/// The embedded default design (Table 1, Example I).
pub fn default_design() -> Design {
    match parse_design(DEFAULT_DESIGN_TOML, "embedded default design") {
        Ok(design) => design,
        // The embedded file is a compile-time constant that the test suite parses.
        Err(e) => unreachable!("{e}"),
    }
}

/// The embedded default system (Table 1, Example I).
pub fn default_system() -> System {
    default_design().system
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct DesignFile {
    #[serde(skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    #[serde(default)]
    y_axis: YAxisField,
    #[serde(skip_serializing_if = "Option::is_none")]
    r_g1_g2_inertial_m: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    r_g1_g2_tra_m: Option<[f64; 3]>,
    powertrain: BodyField,
    frame: BodyField,
    #[serde(default)]
    damping: DampingField,
    #[serde(default)]
    powertrain_mounts: Vec<PowertrainMountField>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    frame_mounts: Vec<FrameMountField>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    suspension: Vec<SuspensionField>,
}

#[derive(Deserialize, Serialize, Default, Clone, Copy)]
#[serde(rename_all = "kebab-case")]
enum YAxisField {
    #[default]
    Horizontal,
    MinimalRotation,
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct BodyField {
    mass_kg: f64,
    inertia_kg_m2: [[f64; 3]; 3],
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct DampingField {
    mu1_per_s: f64,
    mu2_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    loss_factor: Option<f64>,
}

impl Default for DampingField {
    fn default() -> Self {
        let d = Damping::default();
        Self {
            mu1_per_s: d.mu1_per_s,
            mu2_s: d.mu2_s,
            loss_factor: d.loss_factor,
        }
    }
}

#[derive(Deserialize, Serialize, Clone, Copy)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum OrientationField {
    MountingPlane { phi_x_deg: f64 },
    EulerTra { phi_deg: [f64; 3] },
    Inertial {},
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct PowertrainMountField {
    stiffness_n_per_m: [f64; 3],
    orientation: OrientationField,
    #[serde(skip_serializing_if = "Option::is_none")]
    r_g1_inertial_m: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    r_g1_tra_m: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    r_g2_inertial_m: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    r_g2_tra_m: Option<[f64; 3]>,
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct FrameMountField {
    stiffness_n_per_m: [f64; 3],
    orientation: OrientationField,
    #[serde(skip_serializing_if = "Option::is_none")]
    r_g2_inertial_m: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    r_g2_tra_m: Option<[f64; 3]>,
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct SuspensionField {
    stiffness_n_per_m: AxesField,
    damping_n_s_per_m: AxesField,
    #[serde(skip_serializing_if = "Option::is_none")]
    r_g2_inertial_m: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    r_g2_tra_m: Option<[f64; 3]>,
}

/// A wheel spring or damper: one number acts vertically (z'), three are [x', y', z'].
#[derive(Deserialize, Serialize, Clone, Copy)]
#[serde(
    untagged,
    expecting = "a number (vertical, along z') or an array [x', y', z'] along the inertial axes"
)]
enum AxesField {
    Vertical(f64),
    Components([f64; 3]),
}

/// A refused field, before the origin of the file is attached.
struct Refusal {
    field: String,
    reason: String,
}

fn refuse(field: impl Into<String>, reason: impl Into<String>) -> Refusal {
    Refusal {
        field: field.into(),
        reason: reason.into(),
    }
}

/// Within a plausible range (`plausible`), which also refuses NaN and infinities.
fn within(field: &str, value: f64, range: &Range) -> Result<f64, Refusal> {
    range.check(value).map_err(|reason| refuse(field, reason))
}

/// A signed quantity whose magnitude lies within `range`.
fn magnitude(field: &str, value: f64, range: &Range) -> Result<f64, Refusal> {
    range
        .check_magnitude(value)
        .map_err(|reason| refuse(field, reason))
}

fn vector(field: &str, v: [f64; 3], range: &Range) -> Result<Vector3<f64>, Refusal> {
    for (axis, x) in Axis::ALL.iter().zip(v) {
        magnitude(&format!("{field}.{axis}"), x, range)?;
    }
    Ok(Vector3::from(v))
}

/// Exactly one of the two coordinate forms of a position may be given.
fn position(
    field_inertial: &str,
    inertial: Option<[f64; 3]>,
    field_tra: &str,
    tra: Option<[f64; 3]>,
) -> Result<Option<Position>, Refusal> {
    match (inertial, tra) {
        (Some(_), Some(_)) => Err(refuse(
            field_tra,
            format!("give the position once: either `{field_inertial}` or `{field_tra}`"),
        )),
        (Some(r), None) => Ok(Some(Position::inertial(vector(
            field_inertial,
            r,
            &plausible::POSITION_M,
        )?))),
        (None, Some(r)) => Ok(Some(Position::tra(vector(
            field_tra,
            r,
            &plausible::POSITION_M,
        )?))),
        (None, None) => Ok(None),
    }
}

impl BodyField {
    fn into_body(self, field: &str) -> Result<RigidBody, Refusal> {
        let mass_kg = within(
            &format!("{field}.mass_kg"),
            self.mass_kg,
            &plausible::MASS_KG,
        )?;
        let name = format!("{field}.inertia_kg_m2");
        for (i, row) in self.inertia_kg_m2.iter().enumerate() {
            for (j, &x) in row.iter().enumerate() {
                let entry = format!("{name}[{i}][{j}]");
                if i == j {
                    within(&entry, x, &plausible::INERTIA_KG_M2)?;
                } else {
                    magnitude(&entry, x, &plausible::INERTIA_KG_M2)?;
                }
            }
        }
        let inertia = Matrix3::from_fn(|i, j| self.inertia_kg_m2[i][j]);
        let scale = inertia.abs().max();
        if (inertia - inertia.transpose()).abs().max() > 1e-9 * scale {
            return Err(refuse(
                name,
                "must be symmetric (Eq. 2b: the off-diagonal entries are the negated products of inertia)",
            ));
        }
        if inertia.cholesky().is_none() {
            return Err(refuse(
                name,
                "must be positive definite (a rigid body's inertia matrix has positive eigenvalues)",
            ));
        }
        let body = RigidBody {
            mass_kg,
            inertia_kg_m2: inertia,
        };
        if body.prism_lengths_m().is_none() {
            return Err(refuse(
                name,
                "the moments of inertia break the triangle inequality of Eq. (19): each of \
                 I_x, I_y, I_z must be less than the sum of the other two (no rigid body, and \
                 no prism of this mass, has these moments)",
            ));
        }
        Ok(body)
    }
}

fn element(
    field: &str,
    stiffness: [f64; 3],
    orientation: OrientationField,
) -> Result<MountElement, Refusal> {
    for (axis, k) in Axis::ALL.iter().zip(stiffness) {
        within(
            &format!("{field}.stiffness_n_per_m.{axis}"),
            k,
            &plausible::STIFFNESS_N_PER_M,
        )?;
    }
    let orientation = match orientation {
        OrientationField::MountingPlane { phi_x_deg } => MountOrientation::MountingPlane {
            phi_x_rad: magnitude(
                &format!("{field}.orientation.phi_x_deg"),
                phi_x_deg,
                &plausible::ANGLE_DEG,
            )?
            .to_radians(),
        },
        OrientationField::EulerTra { phi_deg } => MountOrientation::EulerTra {
            phi_rad: vector(
                &format!("{field}.orientation.phi_deg"),
                phi_deg,
                &plausible::ANGLE_DEG,
            )?
            .map(f64::to_radians),
        },
        OrientationField::Inertial {} => MountOrientation::Inertial,
    };
    Ok(MountElement {
        stiffness_n_per_m: Vector3::from(stiffness),
        orientation,
    })
}

/// Components along Γ', each zero or within `range`; `at_least_one` refuses an element that
/// restrains nothing.
fn axes(
    field: &str,
    value: AxesField,
    range: &Range,
    at_least_one: bool,
) -> Result<Vector3<f64>, Refusal> {
    let component = |name: &str, x: f64| {
        if x == 0.0 {
            Ok(x)
        } else {
            within(name, x, range)
        }
    };
    let v = match value {
        AxesField::Vertical(z) => Vector3::new(0.0, 0.0, component(field, z)?),
        AxesField::Components(v) => {
            for (axis, x) in Axis::ALL.iter().zip(v) {
                component(&format!("{field}.{axis}"), x)?;
            }
            Vector3::from(v)
        }
    };
    if at_least_one && v == Vector3::zeros() {
        return Err(refuse(
            field,
            "at least one component must be positive (this wheel spring would hold nothing)",
        ));
    }
    Ok(v)
}

impl SuspensionField {
    fn into_suspension(self, field: &str) -> Result<WheelSuspension, Refusal> {
        let from_frame = position(
            &format!("{field}.r_g2_inertial_m"),
            self.r_g2_inertial_m,
            &format!("{field}.r_g2_tra_m"),
            self.r_g2_tra_m,
        )?
        .ok_or_else(|| {
            refuse(
                format!("{field}.r_g2_inertial_m"),
                "missing: locate the wheel spring from the frame c.g.",
            )
        })?;
        Ok(WheelSuspension {
            stiffness_n_per_m: axes(
                &format!("{field}.stiffness_n_per_m"),
                self.stiffness_n_per_m,
                &plausible::STIFFNESS_N_PER_M,
                true,
            )?,
            damping_n_s_per_m: axes(
                &format!("{field}.damping_n_s_per_m"),
                self.damping_n_s_per_m,
                &plausible::DAMPING_N_S_PER_M,
                false,
            )?,
            from_frame,
        })
    }
}

impl DesignFile {
    fn into_system(self) -> Result<System, Refusal> {
        let powertrain = self.powertrain.into_body("powertrain")?;
        let frame = self.frame.into_body("frame")?;
        let r_g1_g2 = position(
            "r_g1_g2_inertial_m",
            self.r_g1_g2_inertial_m,
            "r_g1_g2_tra_m",
            self.r_g1_g2_tra_m,
        )?
        .ok_or_else(|| {
            refuse(
                "r_g1_g2_inertial_m",
                "missing: the frame c.g. must be located from the powertrain c.g. (Eq. 20)",
            )
        })?;
        let damping = Damping {
            mu1_per_s: within(
                "damping.mu1_per_s",
                self.damping.mu1_per_s,
                &plausible::MU1_PER_S,
            )?,
            mu2_s: within("damping.mu2_s", self.damping.mu2_s, &plausible::MU2_S)?,
            loss_factor: self
                .damping
                .loss_factor
                .map(|eta| within("damping.loss_factor", eta, &plausible::LOSS_FACTOR))
                .transpose()?,
        };
        if self.powertrain_mounts.is_empty() {
            return Err(refuse(
                "powertrain_mounts",
                "at least one powertrain mount is needed",
            ));
        }
        if self.frame_mounts.is_empty() && self.suspension.is_empty() {
            return Err(refuse(
                "frame_mounts",
                "at least one frame mount or [[suspension]] entry is needed (a free frame has \
                 rigid-body modes at 0 Hz)",
            ));
        }
        let powertrain_mounts = self
            .powertrain_mounts
            .into_iter()
            .enumerate()
            .map(|(i, m)| {
                let field = format!("powertrain_mounts[{i}]");
                let from_powertrain = position(
                    &format!("{field}.r_g1_inertial_m"),
                    m.r_g1_inertial_m,
                    &format!("{field}.r_g1_tra_m"),
                    m.r_g1_tra_m,
                )?;
                let from_frame = position(
                    &format!("{field}.r_g2_inertial_m"),
                    m.r_g2_inertial_m,
                    &format!("{field}.r_g2_tra_m"),
                    m.r_g2_tra_m,
                )?;
                if from_powertrain.is_none() && from_frame.is_none() {
                    return Err(refuse(
                        format!("{field}.r_g1_inertial_m"),
                        "missing: locate the mount from the powertrain (r_g1_*) or the frame (r_g2_*)",
                    ));
                }
                Ok(PowertrainMount {
                    element: element(&field, m.stiffness_n_per_m, m.orientation)?,
                    from_powertrain,
                    from_frame,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let frame_mounts = self
            .frame_mounts
            .into_iter()
            .enumerate()
            .map(|(i, m)| {
                let field = format!("frame_mounts[{i}]");
                let from_frame = position(
                    &format!("{field}.r_g2_inertial_m"),
                    m.r_g2_inertial_m,
                    &format!("{field}.r_g2_tra_m"),
                    m.r_g2_tra_m,
                )?
                .ok_or_else(|| {
                    refuse(
                        format!("{field}.r_g2_inertial_m"),
                        "missing: locate the frame mount from the frame c.g.",
                    )
                })?;
                Ok(FrameMount {
                    element: element(&field, m.stiffness_n_per_m, m.orientation)?,
                    from_frame,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let suspension = self
            .suspension
            .into_iter()
            .enumerate()
            .map(|(i, wheel)| wheel.into_suspension(&format!("suspension[{i}]")))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(System {
            powertrain,
            frame,
            powertrain_mounts,
            frame_mounts,
            suspension,
            r_g1_g2,
            y_axis: match self.y_axis {
                YAxisField::Horizontal => YAxisChoice::Horizontal,
                YAxisField::MinimalRotation => YAxisChoice::MinimalRotation,
            },
            damping,
        })
    }
}
