//! The engine part of `rollaxis coupling`: firing-order harmonics at idle and over a run-up,
//! applied as torque about the crankshaft axis, answered by the coupled model and by the
//! grounded powertrain model.

use nalgebra::Vector6;
use serde::Serialize;

use crate::analysis::engine_orders::{
    self, Engine, EngineError, OrderHarmonic, OrderResponse, RunUpPoint,
};
use crate::analysis::frf::Complex64;
use crate::assembly::{DOF_NAMES, DOF_SI_UNITS};

use super::ReportError;
use super::finite;
use super::loaded::Loaded;
use super::ordered::OrderedMap;
use super::table::Table;

/// The engine-order inputs as asked for (`--engine-rpm`, `--cylinders`, …), before they are
/// checked against each other.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineInputs {
    /// Engine speed at idle [rpm]; without it no engine orders are computed.
    pub engine_rpm: Option<f64>,
    pub cylinders: u32,
    /// Strokes per working cycle: 2 or 4.
    pub strokes: u32,
    /// Harmonics as multiples of the firing frequency.
    pub orders: Vec<f64>,
    /// Torque amplitude of each harmonic about the crankshaft axis [N·m], one per order; empty:
    /// the spectrum's torque for every harmonic.
    pub order_torques_n_m: Vec<f64>,
    /// End speed of a run-up from `engine_rpm` [rpm].
    pub run_up_to_rpm: Option<f64>,
    /// Speeds of the run-up, both ends included.
    pub run_up_points: usize,
}

/// What the engine flags ask for, validated before anything is computed.
pub struct EngineRequest {
    engine: Engine,
    idle_rpm: f64,
    harmonics: Vec<OrderHarmonic>,
    run_up: Option<(f64, usize)>,
}

impl EngineInputs {
    /// `None` without --engine-rpm; `torque_n_m` is the amplitude of every harmonic unless
    /// --order-torques-n-m lists them.
    pub fn request(&self, torque_n_m: f64) -> Result<Option<EngineRequest>, ReportError> {
        let Some(idle_rpm) = self.engine_rpm else {
            return Ok(None);
        };
        let engine = Engine::new(self.cylinders, self.strokes).map_err(flag_error)?;
        let torques = if self.order_torques_n_m.is_empty() {
            vec![torque_n_m; self.orders.len()]
        } else if self.order_torques_n_m.len() == self.orders.len() {
            self.order_torques_n_m.clone()
        } else {
            return Err(ReportError::Flag {
                flag: "--order-torques-n-m",
                reason: format!(
                    "gives {} torques for {} --orders entries; give one per order",
                    self.order_torques_n_m.len(),
                    self.orders.len()
                ),
            });
        };
        if self.run_up_to_rpm == Some(idle_rpm) {
            return Err(ReportError::Flag {
                flag: "--run-up-to-rpm",
                reason: format!("must differ from --engine-rpm ({idle_rpm} rpm)"),
            });
        }
        Ok(Some(EngineRequest {
            engine,
            idle_rpm,
            harmonics: self
                .orders
                .iter()
                .zip(torques)
                .map(|(&multiple, torque_n_m)| OrderHarmonic {
                    multiple,
                    torque_n_m,
                })
                .collect(),
            run_up: self.run_up_to_rpm.map(|end| (end, self.run_up_points)),
        }))
    }
}

/// The library names its inputs after its own fields; on the command line they are flags.
fn flag_error(e: EngineError) -> ReportError {
    let flag = match e {
        EngineError::Cylinders => "--cylinders",
        EngineError::Strokes(_) => "--strokes",
        EngineError::Rpm(_) => "--engine-rpm",
        EngineError::Points(_) => "--run-up-points",
        EngineError::Multiple { .. } => "--orders",
        EngineError::Torque { .. } => "--order-torques-n-m",
    };
    ReportError::Flag {
        flag,
        reason: e.to_string(),
    }
}

#[derive(Debug, Serialize)]
pub struct EngineReport {
    pub cylinders: u32,
    pub strokes: u32,
    /// Firings per crankshaft revolution.
    pub firing_order: f64,
    pub idle: SpeedReport,
    /// One entry per run-up speed; empty without --run-up-to-rpm.
    pub run_up: Vec<SpeedReport>,
}

#[derive(Debug, Serialize)]
pub struct SpeedReport {
    pub rpm: f64,
    pub firing_frequency_hz: f64,
    pub orders: Vec<OrderReport>,
}

#[derive(Debug, Serialize)]
pub struct OrderReport {
    /// Multiple of the firing frequency (--orders).
    pub multiple: f64,
    /// The same harmonic counted per crankshaft revolution: multiple × firing order.
    pub engine_order: f64,
    pub frequency_hz: f64,
    pub torque_n_m: f64,
    /// |q_g1| of the coupled model per DOF (Γ_TRA), keyed as the spectrum's: `eps_x_m` …
    /// `theta_z_rad`.
    pub coupled: OrderedMap<f64>,
    /// |q0_e| of the grounded powertrain model per DOF.
    pub grounded: OrderedMap<f64>,
    /// ‖q_g1 − q0_e‖/‖q_g1‖.
    pub grounded_model_error: f64,
    pub within_tolerance: bool,
}

pub fn report(
    loaded: &Loaded,
    request: &EngineRequest,
    tolerance: f64,
) -> Result<EngineReport, ReportError> {
    let a = &loaded.assembled;
    let engine = &request.engine;
    let idle = engine_orders::steady_speed(a, engine, request.idle_rpm, &request.harmonics)
        .map_err(flag_error)?;
    let run_up = match request.run_up {
        Some((end_rpm, points)) => engine_orders::run_up(
            a,
            engine,
            request.idle_rpm,
            end_rpm,
            points,
            &request.harmonics,
        )
        .map_err(flag_error)?,
        None => Vec::new(),
    };
    let speed = |point: &RunUpPoint| -> Result<SpeedReport, ReportError> {
        Ok(SpeedReport {
            rpm: point.rpm,
            firing_frequency_hz: engine.firing_frequency_hz(point.rpm),
            orders: point
                .orders
                .iter()
                .map(|o| order_report(loaded, engine, o, point.rpm, tolerance))
                .collect::<Result<_, _>>()?,
        })
    };
    Ok(EngineReport {
        cylinders: engine.cylinders(),
        strokes: engine.strokes(),
        firing_order: engine.firing_order(),
        idle: speed(&RunUpPoint {
            rpm: request.idle_rpm,
            orders: idle,
        })?,
        run_up: run_up.iter().map(speed).collect::<Result<_, _>>()?,
    })
}

fn order_report(
    loaded: &Loaded,
    engine: &Engine,
    o: &OrderResponse,
    rpm: f64,
    tolerance: f64,
) -> Result<OrderReport, ReportError> {
    let what = |quantity: String| {
        move || {
            format!(
                "the {quantity} at {rpm} rpm, {} × firing frequency",
                o.harmonic.multiple
            )
        }
    };
    let magnitudes =
        |q: &Vector6<Complex64>, model: &str| -> Result<OrderedMap<f64>, ReportError> {
            let values = DOF_NAMES
                .iter()
                .zip(DOF_SI_UNITS)
                .enumerate()
                .map(|(j, (name, unit))| {
                    let quantity = format!("{model} response {name}");
                    finite::check(&loaded.origin, what(quantity), q[j].norm())
                        .map(|v| (format!("{name}_{unit}"), v))
                })
                .collect::<Result<_, _>>()?;
            Ok(OrderedMap(values))
        };
    let grounded_model_error = finite::check(
        &loaded.origin,
        what("grounded-model error".to_string()),
        o.grounded_model_error(),
    )?;
    Ok(OrderReport {
        multiple: o.harmonic.multiple,
        engine_order: o.harmonic.multiple * engine.firing_order(),
        frequency_hz: o.frequency_hz,
        torque_n_m: o.harmonic.torque_n_m,
        coupled: magnitudes(&o.q_g1, "coupled")?,
        grounded: magnitudes(&o.q_g1_grounded, "grounded")?,
        grounded_model_error,
        within_tolerance: grounded_model_error <= tolerance,
    })
}

/// |θx| in degrees and |ε| (the length of the translation) in millimetres.
fn theta_x_deg(q: &OrderedMap<f64>) -> f64 {
    q.0[3].1.to_degrees()
}

fn translation_mm(q: &OrderedMap<f64>) -> f64 {
    q.0[..3].iter().map(|(_, v)| v * v).sum::<f64>().sqrt() * 1e3
}

fn order_table<'a>(speeds: impl IntoIterator<Item = &'a SpeedReport>) -> String {
    let mut t = Table::new([
        "rpm",
        "× f_fire",
        "order",
        "f [Hz]",
        "T [N·m]",
        "|θx| coupled [deg]",
        "|θx| grounded [deg]",
        "|ε| coupled [mm]",
        "|ε| grounded [mm]",
        "grounded error",
    ]);
    let rows = speeds
        .into_iter()
        .flat_map(|s| s.orders.iter().map(move |o| (s.rpm, o)));
    for (rpm, o) in rows {
        t.row([
            format!("{rpm:.0}"),
            format!("{}", o.multiple),
            format!("{}", o.engine_order),
            format!("{:.2}", o.frequency_hz),
            format!("{}", o.torque_n_m),
            format!("{:.3e}", theta_x_deg(&o.coupled)),
            format!("{:.3e}", theta_x_deg(&o.grounded)),
            format!("{:.3e}", translation_mm(&o.coupled)),
            format!("{:.3e}", translation_mm(&o.grounded)),
            format!(
                "{:.2e}{}",
                o.grounded_model_error,
                if o.within_tolerance { "" } else { " *" }
            ),
        ]);
    }
    t.to_string()
}

pub fn render(r: &EngineReport) -> String {
    let mut out = format!(
        "Engine orders: {} cylinders, {}-stroke, {} firings per revolution; torque about the \
         crankshaft axis x'\n",
        r.cylinders, r.strokes, r.firing_order
    );
    out.push_str(&format!(
        "Idle {} rpm (firing frequency {:.2} Hz):\n",
        r.idle.rpm, r.idle.firing_frequency_hz
    ));
    out.push_str(&order_table([&r.idle]));
    if !r.run_up.is_empty() {
        out.push_str("Run-up:\n");
        out.push_str(&order_table(&r.run_up));
    }
    let outside = std::iter::once(&r.idle)
        .chain(&r.run_up)
        .flat_map(|s| &s.orders)
        .any(|o| !o.within_tolerance);
    if outside {
        out.push_str("* the grounded model is outside the tolerance at this harmonic\n");
    }
    out
}
