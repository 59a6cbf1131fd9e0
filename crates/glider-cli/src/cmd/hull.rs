//! `glider hull`: the Myring hull of a torpedo-shaped glider: dimensions, hydrostatics, added
//! masses, the ITTC meshing numbers, an STL surface for CFD meshing and an SVG of the profile.
use crate::common::{Outputs, print_json};
use anyhow::{Context, Result, bail};
use myring_geometry::{FlowConditions, HullReport, Myring, stl, svg};
use std::path::PathBuf;

/// Flags of `glider hull`.
#[derive(Debug, clap::Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example (the CFD paper's \"Hulke\"):\n  glider hull --nose-length 0.042 --body-length 0.688 --tail-length 0.1 --diameter 0.085 \\\n      --nose-index 3 --tail-angle-deg 25 --speed 0.5 --density 1005 --viscosity 1.33e-3 --y-plus 2.4 --json"
)]
pub struct Args {
    /// Nose length a (m).
    #[arg(long, value_name = "A")]
    nose_length: f64,
    /// Parallel mid-body length b (m).
    #[arg(long, value_name = "B")]
    body_length: f64,
    /// Tail length c (m).
    #[arg(long, value_name = "C")]
    tail_length: f64,
    /// Maximum diameter D (m).
    #[arg(long, value_name = "D")]
    diameter: f64,
    /// Nose index n of the Myring profile.
    #[arg(long, value_name = "N")]
    nose_index: f64,
    /// Tail half-angle theta_t (deg).
    #[arg(long, value_name = "T")]
    tail_angle_deg: f64,
    /// Flow speed V [m/s] (with --density and --viscosity: the ITTC numbers).
    #[arg(long, value_name = "V", requires_all = ["density", "viscosity"])]
    speed: Option<f64>,
    /// Water density rho [kg/m^3] (with --speed and --viscosity; without the flow flags the
    /// displaced mass uses 1025 kg/m^3, sea water).
    #[arg(long, value_name = "RHO")]
    density: Option<f64>,
    /// Dynamic viscosity mu [kg/(m s)].
    #[arg(long, value_name = "MU")]
    viscosity: Option<f64>,
    /// Target y+ of the first cell.
    #[arg(long, value_name = "YP", default_value_t = 1.0, requires = "speed")]
    y_plus: f64,
    /// Write the hull surface as binary STL.
    #[arg(long, value_name = "hull.stl")]
    stl: Option<PathBuf>,
    /// Write ASCII instead of binary STL.
    #[arg(long, requires = "stl")]
    ascii: bool,
    /// Stations along the hull in the STL.
    #[arg(long, value_name = "N", default_value_t = stl::DEFAULT_N_AXIAL)]
    stl_axial: usize,
    /// Points around the hull in the STL.
    #[arg(long, value_name = "N", default_value_t = stl::DEFAULT_N_CIRC)]
    stl_circumferential: usize,
    /// Write an SVG plot of the profile.
    #[arg(long, value_name = "profile.svg")]
    svg: Option<PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    let mut outputs = Outputs::plan(&[("--stl", a.stl.as_ref()), ("--svg", a.svg.as_ref())])?;
    let hull = Myring::new(
        a.nose_length,
        a.body_length,
        a.tail_length,
        a.diameter,
        a.nose_index,
        a.tail_angle_deg.to_radians(),
    )
    .map_err(|e| {
        // The angle in radians helps only with an error about the tail angle.
        let about_tail = matches!(e, myring_geometry::HullError::TailNotMonotone { .. })
            || matches!(e, myring_geometry::HullError::Invalid { parameter, .. } if parameter.starts_with("tail_angle"));
        let e = anyhow::Error::new(e);
        if about_tail {
            e.context(format!("--tail-angle-deg {} is {:.6} rad", a.tail_angle_deg, a.tail_angle_deg.to_radians()))
        } else {
            e
        }
    })?;
    let flow = match (a.speed, a.density, a.viscosity) {
        (Some(v), Some(rho), Some(mu)) => Some(FlowConditions::new(v, rho, mu, a.y_plus)?),
        (None, None, None) => None,
        (None, Some(_), _) | (None, _, Some(_)) => bail!("--density and --viscosity need --speed"),
        _ => bail!("--speed needs --density and --viscosity"),
    };
    let report = HullReport::new(&hull, flow.as_ref())?;
    if a.stl.is_some() {
        let mut buf = Vec::new();
        if a.ascii {
            stl::write_ascii(&hull, a.stl_axial, a.stl_circumferential, &mut buf)
                .context("--stl-axial and --stl-circumferential")?;
        } else {
            stl::write_binary(&hull, a.stl_axial, a.stl_circumferential, &mut buf)
                .context("--stl-axial and --stl-circumferential")?;
        }
        outputs.put("--stl", buf);
    }
    if a.svg.is_some() {
        outputs.put("--svg", svg::profile_svg(&hull).into_bytes());
    }
    outputs.commit()?;
    let value = serde_json::to_value(report)?;
    if a.json {
        return print_json(&value);
    }
    outln!("Myring hull")?;
    table("", &value)
}

/// The JSON report as `key.sub value` lines, nested objects flattened.
fn table(prefix: &str, value: &serde_json::Value) -> Result<()> {
    match value {
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                table(&key, v)?;
            }
        }
        serde_json::Value::String(s) => outln!("  {prefix:<34} {s}")?,
        serde_json::Value::Null => {}
        v => outln!("  {prefix:<34} {v}")?,
    }
    Ok(())
}
