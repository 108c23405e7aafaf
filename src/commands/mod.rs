//! One module per subcommand.

pub mod analyze;
pub mod build;
pub mod check;
pub mod demo;
pub mod demonstrate;
pub mod diff;
pub mod eval;
pub mod explain;
pub mod fmt;
pub mod output;
pub mod plot;
pub mod report;
pub mod run;
pub mod send;
pub mod sim;
pub mod sim_robot;

/// A clap value parser for a finite number above zero (rates, stiffnesses):
/// a bad flag is refused where it enters, naming the flag.
pub fn positive_number(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("must be a finite number above zero, not {v}")),
        Err(e) => Err(e.to_string()),
    }
}
