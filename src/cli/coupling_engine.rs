//! The engine flags of `rollaxis coupling` (`report::coupling_engine` checks and answers them).

use clap::Args;

use rollaxis::report::coupling_engine::EngineInputs;

use super::values;

#[derive(Debug, Args)]
pub struct EngineArgs {
    /// Engine speed at idle [rpm]: adds the responses to the firing-order torques.
    #[arg(long, value_name = "RPM", value_parser = values::speed_rpm, allow_hyphen_values = true)]
    pub engine_rpm: Option<f64>,
    /// Number of cylinders (evenly spaced firing).
    #[arg(long, value_name = "N", default_value_t = 4, requires = "engine_rpm",
          value_parser = cylinders, allow_hyphen_values = true)]
    pub cylinders: u32,
    /// Strokes per working cycle: 2 or 4.
    #[arg(long, value_name = "N", default_value_t = 4, requires = "engine_rpm",
          value_parser = strokes, allow_hyphen_values = true)]
    pub strokes: u32,
    /// Harmonics to apply, as multiples of the firing frequency (1 = the firing frequency,
    /// 0.5 = a half order), comma separated.
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_values_t = [1.0, 2.0],
          requires = "engine_rpm", value_parser = values::positive, allow_hyphen_values = true)]
    pub orders: Vec<f64>,
    /// Torque amplitude of each harmonic about the crankshaft axis [N·m], comma separated, one
    /// per --orders entry. Default: --torque-n-m for every harmonic.
    #[arg(long, value_name = "LIST", value_delimiter = ',', requires = "engine_rpm",
          value_parser = values::torque_n_m, allow_hyphen_values = true)]
    pub order_torques_n_m: Vec<f64>,
    /// End speed of a run-up from --engine-rpm [rpm].
    #[arg(long, value_name = "RPM", requires = "engine_rpm",
          value_parser = values::speed_rpm, allow_hyphen_values = true)]
    pub run_up_to_rpm: Option<f64>,
    /// Speeds of the run-up, both ends included.
    #[arg(long, value_name = "N", default_value_t = 21, requires = "run_up_to_rpm",
          value_parser = values::points, allow_hyphen_values = true)]
    pub run_up_points: usize,
}

fn cylinders(s: &str) -> Result<u32, String> {
    match s.trim().parse::<u32>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("must be a whole number of at least 1, got `{s}`")),
    }
}

fn strokes(s: &str) -> Result<u32, String> {
    match s.trim() {
        "2" => Ok(2),
        "4" => Ok(4),
        _ => Err(format!(
            "must be 2 (two-stroke) or 4 (four-stroke), got `{s}`"
        )),
    }
}

impl EngineArgs {
    pub fn inputs(&self) -> EngineInputs {
        EngineInputs {
            engine_rpm: self.engine_rpm,
            cylinders: self.cylinders,
            strokes: self.strokes,
            orders: self.orders.clone(),
            order_torques_n_m: self.order_torques_n_m.clone(),
            run_up_to_rpm: self.run_up_to_rpm,
            run_up_points: self.run_up_points,
        }
    }
}
