//! The report's figures regenerated for the project's optimal and conventional inputs:
//! inputs (report Figs. 7-8), output sensitivities (Figs. 9-26), angle of attack and pitch
//! (Figs. 27-28), trajectory (Fig. 29) and velocities (Figs. 30-32).
use crate::input::InputRun;
use crate::plot::{CONVENTIONAL, OPTIMAL, Panel, Series, figure};
use anyhow::Result;
use plotters::style::RGBColor;
use std::path::Path;

const OUTPUTS: [&str; 3] = ["Omega2", "v1", "v3"];
const OUTPUT_UNITS: [&str; 3] = ["rad/s", "m/s", "m/s"];
const K_UNITS: [&str; 6] = ["kg/m", "kg/m/rad", "kg/m", "kg/m/rad^2", "kg", "kg/rad"];

fn both(opt: &InputRun, conv: &InputRun, f: impl Fn(&InputRun) -> Vec<(f64, f64)>) -> Vec<Series> {
    vec![
        Series { label: "optimal".into(), points: f(opt), color: OPTIMAL, dashed: false },
        Series { label: "conventional".into(), points: f(conv), color: CONVENTIONAL, dashed: false },
    ]
}

fn input_panel(run: &InputRun, title: &str) -> Panel {
    let cmd = |engine: usize| {
        let st = run.schedule.stages();
        let mut pts = Vec::new();
        for (k, s) in st.iter().enumerate() {
            let end = st.get(k + 1).map_or(run.duration, |n| n.t_start);
            let c = if engine == 0 { s.fore_cmd } else { s.aft_cmd };
            pts.push((s.t_start, c));
            pts.push((end, c));
        }
        pts
    };
    let fill = |engine: usize| {
        run.trajectory.iter().map(|s| (s.t, if engine == 0 { s.fills.0 } else { s.fills.1 })).collect::<Vec<_>>()
    };
    // Commands in a light shade with markers, fills in the full colour: four distinct lines.
    let (fore, aft) = (RGBColor(0, 120, 60), RGBColor(150, 60, 170));
    let (fore_cmd, aft_cmd) = (RGBColor(110, 200, 140), RGBColor(215, 160, 225));
    Panel {
        title: title.into(),
        x_label: "t [s]".into(),
        y_label: "water in engine [kg]".into(),
        series: vec![
            Series { label: "fore command".into(), points: cmd(0), color: fore_cmd, dashed: true },
            Series { label: "fore fill".into(), points: fill(0), color: fore, dashed: false },
            Series { label: "aft command".into(), points: cmd(1), color: aft_cmd, dashed: true },
            Series { label: "aft fill".into(), points: fill(1), color: aft, dashed: false },
        ],
    }
}

/// Writes every figure into `dir` and returns their file stems with captions.
pub fn write_all(dir: &Path, opt: &InputRun, conv: &InputRun, names: &[String]) -> Result<Vec<(String, String)>> {
    std::fs::create_dir_all(dir)?;
    let mut out = Vec::new();
    figure(
        &dir.join("inputs"),
        "Ballast inputs (report Figs. 7-8)",
        &[input_panel(opt, "optimal input (Fig. 7)"), input_panel(conv, "conventional input (Fig. 8)")],
    )?;
    out.push(("inputs".into(), "Ballast commands and actual fills of both engines (report Figs. 7-8)".into()));
    for (r, output) in OUTPUTS.iter().enumerate() {
        let panels: Vec<Panel> = names
            .iter()
            .enumerate()
            .map(|(j, name)| Panel {
                title: format!("d{output}/d{name}"),
                x_label: "t [s]".into(),
                y_label: format!("[{} per {}]", OUTPUT_UNITS[r], K_UNITS[j.min(5)]),
                series: both(opt, conv, |run| run.sensitivities.iter().map(|s| (s.t, s.sens[(r, j)])).collect()),
            })
            .collect();
        let stem = format!("sensitivity-{}", output.to_lowercase());
        let figs = format!("{}-{}", 9 + 6 * r, 14 + 6 * r);
        figure(
            &dir.join(&stem),
            &format!("Sensitivities of {output} to the coefficients (report Figs. {figs})"),
            &panels,
        )?;
        out.push((stem, format!("Output sensitivities of {output} to the six coefficients (report Figs. {figs})")));
    }
    let traj = |run: &InputRun, f: &dyn Fn(&glider_model::simulate::Sample) -> f64| {
        run.trajectory.iter().map(|s| (s.t, f(s))).collect::<Vec<_>>()
    };
    figure(
        &dir.join("attitude"),
        "Angle of attack and pitch (report Figs. 27-28)",
        &[
            Panel {
                title: "angle of attack".into(),
                x_label: "t [s]".into(),
                y_label: "alpha [deg]".into(),
                series: both(opt, conv, |r| traj(r, &|s| s.alpha.to_degrees())),
            },
            Panel {
                title: "pitch".into(),
                x_label: "t [s]".into(),
                y_label: "theta [deg]".into(),
                series: both(opt, conv, |r| traj(r, &|s| s.state[2].to_degrees())),
            },
        ],
    )?;
    out.push(("attitude".into(), "Angle of attack and pitch (report Figs. 27-28)".into()));
    figure(
        &dir.join("trajectory"),
        "Vertical-plane trajectory (report Fig. 29)",
        &[Panel {
            title: "trajectory (elevation = -z, z positive down)".into(),
            x_label: "x [m]".into(),
            y_label: "elevation -z [m]".into(),
            series: both(opt, conv, |r| r.trajectory.iter().map(|s| (s.state[0], -s.state[1])).collect()),
        }],
    )?;
    out.push(("trajectory".into(), "Vertical-plane trajectory (report Fig. 29)".into()));
    let vel = |i: usize, title: &str, label: &str| Panel {
        title: title.into(),
        x_label: "t [s]".into(),
        y_label: label.into(),
        series: both(opt, conv, |r| traj(r, &|s| s.state[i])),
    };
    figure(
        &dir.join("velocities"),
        "Velocities (report Figs. 30-32)",
        &[
            vel(4, "velocity along the hull", "v1 [m/s]"),
            vel(5, "velocity normal to the hull", "v3 [m/s]"),
            vel(3, "pitch rate", "Omega2 [rad/s]"),
        ],
    )?;
    out.push(("velocities".into(), "Body velocities v1, v3 and pitch rate Omega2 (report Figs. 30-32)".into()));
    Ok(out)
}
