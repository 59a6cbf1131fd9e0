//! The flags `fisher`, `design` and `identify` share to say what the experiment measures
//! (`--outputs`, `--noise`), how its initial state is defined (`--initial-state`,
//! `--initial-depth`) and which parameters are estimated (`--estimate`).
use crate::common::parse_list;
use anyhow::{Context, Result, bail};
use glider_model::{OutputSet, Parameter};
use sensitivity::{InitialState, Sensors};

/// `--initial-state`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InitialArg {
    /// The state at t = 0 is given (a full t = 0 row of the data, or the flags) and nothing
    /// about it is estimated.
    Known,
    /// The glider starts in a steady glide: its fills are known (--initial-fills or the fill
    /// columns of a t = 0 row) and its attitude and speed are the steady glide of those fills
    /// for the current coefficients, with their exact derivative; without known fills the
    /// glide of --glide-angle-deg/--speed is known and its fills follow the coefficients too.
    Trim,
    /// Omega2, v1, v3 and theta at t = 0 are extra unknowns (omega2_0, v1_0, v3_0, theta_0).
    Estimate,
}

impl From<InitialArg> for InitialState {
    fn from(a: InitialArg) -> Self {
        match a {
            InitialArg::Known => Self::Known,
            InitialArg::Trim => Self::Trim,
            InitialArg::Estimate => Self::Estimate,
        }
    }
}

/// `--outputs`, `--initial-depth` and `--estimate`.
#[derive(Debug, Clone, clap::Args)]
pub struct ObserveArgs {
    /// Sampled outputs, comma separated, any of omega2 (rad/s), v1, v3 (m/s), theta (rad),
    /// depth (m, positive down), speed (m/s), alpha (rad), w (vertical speed, m/s, positive
    /// down); default omega2,v1,v3. With other outputs than the default, --noise gives one
    /// value per output. For `identify --model slocum`: any of pitch, depth, speed (the ADCP's),
    /// w; default pitch,depth.
    #[arg(long, value_name = "LIST")]
    pub outputs: Option<String>,
    /// Depth at t = 0 (m), when depth is an output; without it the depth offset depth0 is an
    /// extra unknown (estimated, reported, in the Fisher matrix).
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    pub initial_depth: Option<f64>,
}

impl ObserveArgs {
    /// The output set.
    pub fn output_set(&self) -> Result<OutputSet> {
        let text = self.outputs.as_deref().unwrap_or("omega2,v1,v3");
        text.parse::<OutputSet>().with_context(|| format!("--outputs {text}"))
    }

    /// The sensors: the outputs with the `--noise` values (required unless the outputs are the
    /// default, whose noise defaults to 1e-3,5e-3,5e-3).
    pub fn sensors(&self, noise: Option<&str>) -> Result<Sensors> {
        let outputs = self.output_set()?;
        let sigma = match noise {
            Some(text) => parse_list("--noise", text)?,
            None if outputs.is_report() => vec![1e-3, 5e-3, 5e-3],
            None => bail!(
                "--noise: give one standard deviation per output of --outputs {outputs} (in their units: rad, m, m/s, rad/s), e.g. --noise 2e-3,0.02,0.01 for theta,depth,speed"
            ),
        };
        if sigma.len() != outputs.outputs().len() {
            bail!(
                "--noise: {} values for the {} outputs {outputs}: give one standard deviation per output",
                sigma.len(),
                outputs.outputs().len()
            );
        }
        Sensors::new(outputs, &sigma).context("--noise")
    }

    /// The known initial depth, checked.
    pub fn depth(&self) -> Result<Option<f64>> {
        match self.initial_depth {
            Some(d) if !d.is_finite() => bail!("--initial-depth {d}: must be a finite depth in m"),
            other => Ok(other),
        }
    }
}

/// Parses `--estimate` (or `--parameters`): a comma-separated list of parameter names.
pub fn parse_parameters(flag: &str, text: &str) -> Result<Vec<Parameter>> {
    text.split(',').map(|s| s.parse::<Parameter>().with_context(|| flag.to_string())).collect()
}
