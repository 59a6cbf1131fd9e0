//! `glider steady`: the steady glide (Leonard & Graver 2001 eqs. 39-46) and the internal-mass
//! configuration that holds it.
use crate::common::{ParamsArg, print_json};
use anyhow::{Result, bail};
use glider_model::GlideSpec;
use glider_model::report::SteadyReport;

/// Flags of `glider steady`.
#[derive(Debug, clap::Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example:\n  glider steady --params params/report-glider.toml --glide-angle-deg -30 --speed 0.4 --json"
)]
pub struct Args {
    #[command(flatten)]
    params: ParamsArg,
    /// Glide-path angle xi (deg) (negative: descending).
    #[arg(long, value_name = "XI", allow_hyphen_values = true)]
    glide_angle_deg: f64,
    /// Speed V [m/s].
    #[arg(long, value_name = "V", conflicts_with = "excess_mass")]
    speed: Option<f64>,
    /// Excess mass m0 (kg) (positive: heavier than the displaced water).
    #[arg(long, value_name = "M0", allow_hyphen_values = true)]
    excess_mass: Option<f64>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    let file = a.params.load()?;
    let spec = match (a.speed, a.excess_mass) {
        (Some(v), None) => GlideSpec::Speed(v),
        (None, Some(m)) => GlideSpec::ExcessMass(m),
        _ => bail!("give either --speed V or --excess-mass M0"),
    };
    let out = serde_json::to_value(SteadyReport::new(&file, a.glide_angle_deg, spec)?)?;
    if a.json {
        return print_json(&out);
    }
    outln!("steady glide of {}", file.source)?;
    for (key, unit) in [
        ("xi_deg", "deg"),
        ("alpha_deg", "deg"),
        ("theta_deg", "deg"),
        ("speed", "m/s"),
        ("v1", "m/s"),
        ("v3", "m/s"),
        ("excess_mass", "kg"),
        ("ballast_mass", "kg"),
        ("rp1", "m"),
        ("rp3", "m"),
        ("pp1", "kg m/s"),
        ("pp3", "kg m/s"),
        ("fore_fill", "kg"),
        ("aft_fill", "kg"),
        ("min_glide_angle_deg", "deg"),
    ] {
        if let Some(v) = out.get(key).and_then(|v| v.as_f64()) {
            outln!("  {key:<20} {v:>14.6} {unit}")?;
        }
    }
    Ok(())
}
