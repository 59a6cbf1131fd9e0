//! `glider simulate`: the twin-engine glider under a ballast schedule, from the steady glide,
//! integrated adaptively (default) or by fixed-step RK4, sampled on an output grid.
use super::noise::ColumnNoise;
use crate::common::{InitialGlide, Outputs, ParamsArg, print_json};
use crate::outputs::Stream;
use anyhow::{Context, Result};
use ballast_actuator::{FillTrajectory, Schedule};
use glider_model::integrate::{Dop853, Dopri5, Integrator, Rk4, Stats};
use glider_model::run_report::{IntegratorReport, RunSummary};
use glider_model::simulate::{Sample, output_grid, run_with as simulate_with};
use glider_model::{QuadraticHydro, TwinEngineGlider};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

/// The integrator to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// The default adaptive method (Dormand-Prince 8(5,3), the same as dop853).
    Adaptive,
    /// Adaptive Dormand-Prince 8(5,3) with 7th-order dense output.
    Dop853,
    /// Adaptive Dormand-Prince 5(4) with 4th-order dense output.
    Dopri5,
    /// Classic fourth-order Runge-Kutta with a fixed step --dt.
    Rk4,
}

/// The dynamic model to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Model {
    /// The vertical-plane twin-engine glider (the report's model).
    Planar,
    /// The 6-DOF Leonard-Graver glider (lateral data from the optional [six_dof] section).
    SixDof,
}

/// Flags of `glider simulate`.
#[derive(Debug, clap::Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example:\n  glider simulate --params params/report-glider.toml --schedule examples/pulses.csv \\\n      --duration 250 --out traj.csv\n\nCSV columns: t [s], x [m], z [m, down], theta [rad], omega2 [rad/s], v1, v3 [m/s],\nalpha [rad], speed [m/s], fore_fill, aft_fill [kg]; with --model six-dof also y [m],\nphi, psi [rad], v2 [m/s], omega1, omega3 [rad/s]."
)]
pub struct Args {
    #[command(flatten)]
    params: ParamsArg,
    /// Input schedule (CSV: t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s). Without
    /// it the fills that hold the initial glide are kept.
    #[arg(long, value_name = "S.csv")]
    schedule: Option<PathBuf>,
    /// Duration of the run (s).
    #[arg(long, value_name = "T")]
    duration: f64,
    #[command(flatten)]
    initial: InitialGlide,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = Method::Adaptive)]
    integrator: Method,
    /// Step (s): the fixed step of RK4 (no error control: the accuracy is yours to check, e.g.
    /// against the adaptive run; at 0.1 s the two agree to about 1e-6 of each output's range on
    /// the report's glider), or the largest step of the adaptive method.
    #[arg(long, value_name = "H")]
    dt: Option<f64>,
    /// Relative tolerance of the adaptive method.
    #[arg(long, default_value_t = 1e-8)]
    rtol: f64,
    /// Absolute tolerance of the adaptive method.
    #[arg(long, default_value_t = 1e-9)]
    atol: f64,
    /// Interval between output rows (s).
    #[arg(long, value_name = "DT", default_value_t = 0.1)]
    output_interval: f64,
    /// Trajectory CSV to write (without it the CSV goes to stdout, unless --json is given).
    #[arg(long, value_name = "traj.csv")]
    out: Option<PathBuf>,
    /// Print a JSON summary (final state, extremes, integrator work) on stdout.
    #[arg(long)]
    json: bool,
    /// Dynamic model: `planar` (vertical plane) or `six-dof` (adds the CSV columns
    /// y,phi,psi,v2,omega1,omega3).
    #[arg(long, value_enum, default_value_t = Model::Planar)]
    model: Model,
    /// Roll input of the six-dof model: lateral offset rP2 of the equivalent movable mass (m)
    /// (starboard positive; default 0).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    rp2: Option<f64>,
    /// Initial heading of the six-dof model (deg) (default 0).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    heading_deg: Option<f64>,
    /// Also write an SVG figure of the 3D path (oblique view and plan view; six-dof only).
    #[arg(long, value_name = "FILE.svg")]
    svg: Option<PathBuf>,
    /// Measurement noise, one standard deviation per column of --noise-columns, in the
    /// columns' units (e.g. 1e-3,5e-3,5e-3 for omega2 (rad/s), v1, v3 (m/s)): the CSV then holds
    /// the noisy values, as a logger would, seeded by --seed.
    #[arg(long, value_name = "S1,S2,..", value_delimiter = ',', allow_negative_numbers = true)]
    noise: Option<Vec<f64>>,
    /// The CSV columns that --noise applies to, in its order.
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "omega2,v1,v3")]
    noise_columns: Vec<String>,
    /// Seed of the noise (the same seed gives the same noise on every platform).
    #[arg(long, value_name = "N", default_value_t = 1)]
    seed: u64,
    /// With --noise, also write the noise-free values as `<name>_clean` columns.
    #[arg(long)]
    keep_clean: bool,
    /// Leave out the t = 0 row (a logger's first record comes one interval after the start).
    #[arg(long)]
    no_initial_row: bool,
}

/// The CSV header of a trajectory.
pub const HEADER: &str = "t,x,z,theta,omega2,v1,v3,alpha,speed,fore_fill,aft_fill";

/// One planar output row in the order of [`HEADER`].
fn planar_row(r: &Sample) -> Vec<f64> {
    let mut row = Vec::with_capacity(11);
    row.push(r.t);
    row.extend(r.state.iter());
    row.extend([r.alpha, r.speed, r.fills.0, r.fills.1]);
    row
}

/// How rows are written: with the flags' noise added and the t = 0 row left out when asked.
struct RowFormat {
    noise: Option<ColumnNoise>,
    skip_initial: bool,
}

impl RowFormat {
    fn new(a: &Args, header: &str) -> Result<Self> {
        let noise = match &a.noise {
            Some(sigma) => Some(ColumnNoise::new(header, &a.noise_columns, sigma, a.seed, a.keep_clean)?),
            None if a.keep_clean => anyhow::bail!("--keep-clean needs --noise"),
            None => None,
        };
        Ok(Self { noise, skip_initial: a.no_initial_row })
    }

    /// The header line of the CSV.
    fn header(&self, header: &str) -> String {
        let mut h = self.noise.as_ref().map_or_else(|| header.to_string(), |n| n.header(header));
        h.push('\n');
        h
    }

    /// The CSV line of `row` into `line` (cleared first); false when the row is left out.
    fn line(&mut self, line: &mut String, mut row: Vec<f64>) -> bool {
        line.clear();
        if self.skip_initial && row[0] == 0.0 {
            return false;
        }
        if let Some(n) = self.noise.as_mut() {
            n.apply(&mut row);
        }
        let _ = write!(line, "{}", row[0]);
        for v in &row[1..] {
            let _ = write!(line, ",{v}");
        }
        line.push('\n');
        true
    }
}

/// The one-line note on stderr of a run written to a file.
fn note_written(a: &Args, rows: usize, stats: &Stats, model: &str) {
    if let Some(out) = &a.out {
        let noise = a.noise.as_ref().map_or(String::new(), |s| {
            let each: Vec<String> = a.noise_columns.iter().zip(s).map(|(c, s)| format!("{c} {s}")).collect();
            format!(", noise on {} (seed {})", each.join(", "), a.seed)
        });
        eprintln!(
            "wrote {}: {rows} rows over {} s ({model}, {}, {} steps{noise})",
            out.display(),
            a.duration,
            format!("{:?}", a.integrator).to_lowercase(),
            stats.steps
        );
    }
}

/// Where the planar rows go.
enum Destination {
    /// The temporary file of `--out`.
    File(Stream),
    /// Standard output.
    Stdout(std::io::BufWriter<std::io::Stdout>),
    /// Nowhere (`--json` without `--out`).
    Nowhere,
}

impl Destination {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        match self {
            Self::File(f) => f.write_all(bytes),
            Self::Stdout(o) => o.write_all(bytes),
            Self::Nowhere => Ok(()),
        }
    }
}

/// The CSV rows of a run, streamed to the temporary file of --out (or to stdout) as they are
/// computed, so memory does not grow with the number of rows.
struct RowWriter {
    dest: Destination,
    format: RowFormat,
    failed: Option<std::io::Error>,
    written: usize,
    line: String,
}

impl RowWriter {
    fn new(a: &Args, outputs: &mut Outputs, header: &str) -> Result<Self> {
        let mut dest = if a.out.is_some() {
            Destination::File(outputs.stream("--out")?)
        } else if !a.json {
            Destination::Stdout(std::io::BufWriter::with_capacity(1 << 16, std::io::stdout()))
        } else {
            Destination::Nowhere
        };
        let format = RowFormat::new(a, header)?;
        let failed = dest.write(format.header(header).as_bytes()).err();
        Ok(Self { dest, format, failed, written: 0, line: String::with_capacity(256) })
    }

    /// Writes one row (after the first write error, nothing more).
    fn row(&mut self, row: Vec<f64>) {
        if self.failed.is_none() && self.format.line(&mut self.line, row) {
            self.written += 1;
            self.failed = self.dest.write(self.line.as_bytes()).err();
        }
    }

    /// Closes the stream (the file of --out waits in `outputs` for the commit) and returns the
    /// rows written; a closed pipe on stdout ends the program quietly with exit 0.
    fn finish(self, a: &Args, outputs: &mut Outputs) -> Result<usize> {
        let failed = match self.dest {
            Destination::File(f) if self.failed.is_none() => {
                outputs.finish(f)?;
                None
            }
            Destination::Stdout(mut o) => self.failed.or_else(|| o.flush().err()),
            _ => self.failed,
        };
        if let Some(e) = failed {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
            let shown = a.out.as_ref().map_or("stdout".to_string(), |p| p.display().to_string());
            return Err(e).with_context(|| format!("{shown}: cannot write"));
        }
        Ok(self.written)
    }
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    let mut outputs = Outputs::plan(&[("--out", a.out.as_ref()), ("--svg", a.svg.as_ref())])?;
    let file = a.params.load()?;
    let engines = file.require_engines()?;
    let (glide, fills0) = a.initial.solve(&file)?;
    let fills0 = fills0.expect("engines present");
    let fills = match &a.schedule {
        Some(path) => {
            let sched = Schedule::from_csv_path(path, engines.capacity)?;
            FillTrajectory::new(&sched, fills0, a.duration).context("--duration")?
        }
        None => {
            if !(a.duration.is_finite() && a.duration > 0.0) {
                anyhow::bail!("--duration {}: must be a positive time in s", ballast_actuator::show_number(a.duration));
            }
            FillTrajectory::constant(fills0, a.duration)
        }
    };
    if a.model == Model::SixDof {
        return six_dof::run(&a, &file, engines, &glide, &fills, outputs);
    }
    for (flag, given) in
        [("--rp2", a.rp2.is_some()), ("--heading-deg", a.heading_deg.is_some()), ("--svg", a.svg.is_some())]
    {
        if given {
            anyhow::bail!("{flag} needs --model six-dof");
        }
    }
    let glider = TwinEngineGlider { vehicle: file.vehicle, engines, hydro: file.hydrodynamics };
    let grid = output_grid(a.duration, a.output_interval).context("--duration and --output-interval")?;
    let y0 = glide.twin_state();
    let mut rows = RowWriter::new(&a, &mut outputs, HEADER)?;
    let mut summary = RunSummary::default();
    let mut sink = |s: &Sample| {
        summary.add(s);
        rows.row(planar_row(s));
    };
    let stats = with_integrator(&a, Planar { glider: &glider, fills: &fills, y0: &y0, grid: &grid, sink: &mut sink })?;
    let written = rows.finish(&a, &mut outputs)?;
    outputs.commit()?;
    note_written(&a, written, &stats, "planar");
    if let Some(top) = summary.top() {
        warn_above_surface(top);
    }
    if a.json {
        let out = a.out.as_ref().map(|p| p.display().to_string());
        let integrator = IntegratorReport::new(&format!("{:?}", a.integrator).to_lowercase(), &stats);
        let report = summary.report(out, written, a.duration, integrator).context("no output samples")?;
        print_json(&serde_json::to_value(report)?)?;
    }
    Ok(())
}

/// Warns when the run leaves the water (z < 0 is above the surface, which the model does
/// not know): the trajectory is then not physical.
fn warn_above_surface(min_depth: f64) {
    if min_depth < 0.0 {
        eprintln!(
            "warning: the glider rises {:.3} m above the surface (z = {min_depth} m; z is positive down): the model has no free surface, so the run is not physical from there on",
            -min_depth
        );
    }
}

/// Runs `job` with the integrator the flags choose.
fn with_integrator<J: IntegratorJob>(a: &Args, job: J) -> Result<J::Out> {
    match a.integrator {
        Method::Adaptive | Method::Dop853 => {
            let mut d = Dop853::new(a.rtol, a.atol)?;
            if let Some(h) = a.dt {
                d = d.with_max_step(h)?;
            }
            job.run(&d)
        }
        Method::Dopri5 => {
            let mut d = Dopri5::new(a.rtol, a.atol)?;
            if let Some(h) = a.dt {
                d = d.with_max_step(h)?;
            }
            job.run(&d)
        }
        Method::Rk4 => {
            let h = a.dt.context("--integrator rk4 needs --dt H (the fixed step in s)")?;
            job.run(&Rk4::new(h)?)
        }
    }
}

/// A run generic over the integrator (`Integrator::integrate` is generic, so each method is its
/// own monomorphised call of the same job).
trait IntegratorJob {
    type Out;
    fn run<I: Integrator>(self, integ: &I) -> Result<Self::Out>;
}

/// The planar run, handing each sample to `sink`.
struct Planar<'a> {
    glider: &'a TwinEngineGlider<f64, QuadraticHydro>,
    fills: &'a FillTrajectory,
    y0: &'a nalgebra::SVector<f64, 6>,
    grid: &'a [f64],
    sink: &'a mut dyn FnMut(&Sample),
}

impl IntegratorJob for Planar<'_> {
    type Out = Stats;
    fn run<I: Integrator>(self, integ: &I) -> Result<Self::Out> {
        let sink = self.sink;
        Ok(simulate_with(self.glider, self.fills, self.y0, self.grid, integ, |s| sink(s))?)
    }
}

/// `--model six-dof`: the same vehicle, schedule and initial glide in the 6-DOF model.
mod six_dof {
    use super::{Args, IntegratorJob, RowWriter, note_written, with_integrator};
    use crate::common::{Outputs, print_json};
    use anyhow::{Context, Result};
    use ballast_actuator::{FillTrajectory, TwinEngines};
    use glider_model::VehicleFile;
    use glider_model::integrate::{Integrator, Stats};
    use glider_model::run_report::{IntegratorReport, SpiralSummary};
    use glider_model::simulate::output_grid;
    use glider_model::six_dof::trajectory::{HEADER_3D, Sample3d, run_with as simulate3d, spiral_svg};
    use glider_model::six_dof::{QuadraticHydro3d, SixDofSection, TwinGlider3d, from_planar};
    use glider_model::steady::SteadyGlide;

    pub(super) fn run(
        a: &Args,
        file: &VehicleFile,
        engines: TwinEngines,
        glide: &SteadyGlide,
        fills: &FillTrajectory,
        mut outputs: Outputs,
    ) -> Result<()> {
        let rp2 = a.rp2.unwrap_or(0.0);
        if !rp2.is_finite() {
            anyhow::bail!("--rp2 {rp2}: must be a finite offset in m");
        }
        let heading = a.heading_deg.unwrap_or(0.0);
        if !heading.is_finite() {
            anyhow::bail!("--heading-deg {heading}: must be a finite angle in deg");
        }
        let (vehicle, hydro) = SixDofSection::resolve(file);
        let glider = TwinGlider3d { vehicle, engines, hydro, rp2 };
        let grid = output_grid(a.duration, a.output_interval).context("--duration and --output-interval")?;
        let y0 = from_planar(&glide.twin_state(), heading.to_radians());
        // Rows stream to the file as they are computed; the figure keeps at most
        // FIGURE_POINTS evenly spaced samples (a path drawn finer than that shows nothing more).
        let mut writer = RowWriter::new(a, &mut outputs, HEADER_3D)?;
        let stride = if a.svg.is_some() { grid.len().div_ceil(FIGURE_POINTS).max(1) } else { usize::MAX };
        let mut figure = Vec::new();
        let mut summary = SpiralSummary::default();
        let mut k = 0usize;
        let mut sink = |s: &Sample3d| {
            summary.add(s);
            if k.is_multiple_of(stride) || k + 1 == grid.len() {
                figure.push(*s);
            }
            k += 1;
            writer.row(s.columns().to_vec());
        };
        let stats = with_integrator(a, Spatial { glider: &glider, fills, y0: &y0, grid: &grid, sink: &mut sink })?;
        let rows = writer.finish(a, &mut outputs)?;
        super::warn_above_surface(summary.top());
        if a.svg.is_some() {
            let svg = spiral_svg(&figure, &format!("6-DOF glide, rP2 = {rp2} m, {} s", a.duration));
            outputs.put("--svg", svg.into_bytes());
        }
        outputs.commit()?;
        note_written(a, rows, &stats, "six-dof");
        if a.json {
            let files =
                (a.out.as_ref().map(|p| p.display().to_string()), a.svg.as_ref().map(|p| p.display().to_string()));
            let integrator = IntegratorReport::new(&format!("{:?}", a.integrator).to_lowercase(), &stats);
            let report = summary.report(files, rows, a.duration, rp2, integrator).context("no output samples")?;
            print_json(&serde_json::to_value(report)?)?;
        }
        Ok(())
    }

    /// The most samples drawn in the --svg figure.
    const FIGURE_POINTS: usize = 20_000;

    /// The 6-DOF run, handing each sample to `sink`.
    struct Spatial<'a> {
        glider: &'a TwinGlider3d<f64, QuadraticHydro3d>,
        fills: &'a FillTrajectory,
        y0: &'a nalgebra::SVector<f64, 12>,
        grid: &'a [f64],
        sink: &'a mut dyn FnMut(&Sample3d),
    }

    impl IntegratorJob for Spatial<'_> {
        type Out = Stats;
        fn run<I: Integrator>(self, integ: &I) -> Result<Self::Out> {
            let sink = self.sink;
            Ok(simulate3d(self.glider, self.fills, self.y0, self.grid, integ, |s| sink(s))?)
        }
    }
}
