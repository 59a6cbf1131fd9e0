//! `glider steady`: the steady glide (Leonard & Graver 2001 eqs. 39-46) and the internal-mass
//! configuration that holds it.
use crate::common::{ParamsArg, print_json};
use anyhow::{Result, bail};
use glider_model::GlideSpec;
use glider_model::steady::{min_glide_angle, steady_glide, twin_fills};
use serde_json::json;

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
    let s = steady_glide(&file.vehicle, &file.hydrodynamics, a.glide_angle_deg.to_radians(), spec)?;
    let fills = match file.engines()? {
        Some(e) => Some(twin_fills(&file.vehicle, &e, &s)?),
        None => None,
    };
    let mut out = json!({
        "xi_deg": a.glide_angle_deg,
        "alpha_deg": s.alpha.to_degrees(),
        "theta_deg": s.theta.to_degrees(),
        "speed": s.speed,
        "v1": s.v1,
        "v3": s.v3,
        "excess_mass": s.excess_mass,
        "ballast_mass": s.ballast_mass,
        "rp1": s.rp1,
        "rp3": file.vehicle.movable_mass_z,
        "pp1": s.pp1,
        "pp3": s.pp3,
        "min_glide_angle_deg": min_glide_angle(&file.hydrodynamics, s.xi.signum()).to_degrees().abs(),
    });
    if let Some((fore, aft)) = fills {
        out["fore_fill"] = json!(fore);
        out["aft_fill"] = json!(aft);
    }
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
