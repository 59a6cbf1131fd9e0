//! The report's study end to end: the optimal design and the conventional input, noisy
//! experiments with each, identification by equation error and output error, and the cost of
//! each input.
use crate::input::InputRun;
use crate::summary::MethodSummary;
use anyhow::{Context, Result};
use ballast_actuator::FillTrajectory;
use dp_optimizer::{DesignConfig, DesignResult, design};
use glider_model::integrate::Dop853;
use glider_model::simulate::{output_grid, run};
use glider_model::{TwinEngineGlider, VehicleFile};
use sensitivity::Experiment;

/// The design part of the study.
pub struct Designs {
    /// Optimal input.
    pub optimal: InputRun,
    /// Conventional input.
    pub conventional: InputRun,
    /// The optimal design's stages (for the table's notes).
    pub result: DesignResult,
    /// Trim fills (initial steady glide).
    pub trim: (f64, f64),
}

fn input_run(
    file: &VehicleFile,
    d: &DesignResult,
    trim: (f64, f64),
    y0: &nalgebra::SVector<f64, 6>,
) -> Result<InputRun> {
    let engines = file.require_engines()?;
    let fills = FillTrajectory::new(&d.schedule, trim, d.duration)?;
    let glider = TwinEngineGlider { vehicle: file.vehicle, engines, hydro: file.hydrodynamics };
    let (trajectory, _) = run(&glider, &fills, y0, &output_grid(d.duration, 0.5)?, &Dop853::new(1e-10, 1e-12)?)?;
    let exp = Experiment::from_file(file)?;
    let times: Vec<f64> = (0..=(d.duration.floor() as usize)).map(|k| k as f64).collect();
    let sensitivities = exp.history(&d.schedule, y0, trim, d.duration, &times)?;
    Ok(InputRun {
        schedule: d.schedule.clone(),
        duration: d.duration,
        cost: d.cost,
        max_abs_alpha_deg: d.max_abs_alpha_deg,
        crb_sd: d.fim.crb_sd().context("Cramer-Rao bounds")?,
        trajectory,
        sensitivities,
    })
}

/// Runs the design of the report's glider with the default configuration.
pub fn designs(file: &VehicleFile, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<Designs> {
    // Table 1 is the report's problem: its grid (one amplitude for both engines, commands beyond
    // 0..capacity illegal), like for like with the report's DP.
    let mut cfg = DesignConfig::default();
    cfg.search.space = dp_optimizer::Space::ReportGrid.into();
    let (opt, conv) = design(file, &cfg, progress)?;
    let engines = file.require_engines()?;
    let glide = glider_model::steady::steady_glide(
        &file.vehicle,
        &file.hydrodynamics,
        cfg.experiment.glide_angle_deg.to_radians(),
        glider_model::GlideSpec::Speed(cfg.experiment.speed),
    )?;
    let trim = glider_model::steady::twin_fills(&file.vehicle, &engines, &glide)?;
    let y0 = glide.twin_state();
    Ok(Designs {
        optimal: input_run(file, &opt, trim, &y0)?,
        conventional: input_run(file, &conv, trim, &y0)?,
        result: opt,
        trim,
    })
}

/// The whole study.
pub struct Study {
    /// Noisy experiments per input and method.
    pub runs: usize,
    /// True coefficients.
    pub truth: Vec<f64>,
    /// Their names.
    pub names: Vec<String>,
    /// The designed and conventional inputs.
    pub designs: Designs,
    /// Equation error: (optimal, conventional).
    pub ee: (MethodSummary, MethodSummary),
    /// Output error: (optimal, conventional).
    pub oe: (MethodSummary, MethodSummary),
}

impl Study {
    /// Runs the study with `runs` experiments per input.
    pub fn run(runs: usize, bar: &indicatif::ProgressBar, started: std::time::Instant) -> Result<Self> {
        let file = VehicleFile::report();
        crate::phase(bar, started, "optimal input design");
        let progress = |done: usize, total: usize| bar.set_position((50 * done / total.max(1)) as u64);
        let designs = designs(&file, &progress)?;
        let truth = file.hydrodynamics.six().to_vec();
        let names = glider_model::Parameter::SIX.iter().map(|p| p.name().to_string()).collect();
        let y0 = designs.optimal.trajectory[0].state;
        let y0 = nalgebra::SVector::<f64, 6>::from(y0);
        crate::phase(bar, started, "identification");
        let mut done = 0usize;
        let total = 2 * runs;
        let mut tick = |k: usize| {
            done += k;
            bar.set_position(50 + (45 * done / total) as u64);
        };
        let (ee_opt, oe_opt) =
            crate::identify::summaries(&file, &designs.optimal, designs.trim, &y0, runs, 1_000, &mut tick)?;
        let (ee_conv, oe_conv) =
            crate::identify::summaries(&file, &designs.conventional, designs.trim, &y0, runs, 2_000, &mut tick)?;
        Ok(Self { runs, truth, names, designs, ee: (ee_opt, ee_conv), oe: (oe_opt, oe_conv) })
    }

    /// The fixture: the numbers and the tolerances used to compare them.
    pub fn fixture(&self) -> serde_json::Value {
        let d = &self.designs;
        serde_json::json!({
            "tolerance": {"relative": crate::fixture::RELATIVE, "absolute": crate::fixture::ABSOLUTE, "why": crate::fixture::WHY},
            "runs": self.runs,
            "parameters": self.names,
            "true": self.truth,
            "cost": {"optimal": d.optimal.cost, "conventional": d.conventional.cost},
            "duration": {"optimal": d.optimal.duration, "conventional": d.conventional.duration},
            "crb_sd": {"optimal": d.optimal.crb_sd, "conventional": d.conventional.crb_sd},
            "equation_error": {"optimal": self.ee.0.json(), "conventional": self.ee.1.json()},
            "output_error": {"optimal": self.oe.0.json(), "conventional": self.oe.1.json()},
        })
    }

    /// The sentence on what agrees with the report, from the numbers.
    fn agreement(&self, ratio: f64) -> String {
        let (ee, oe) = (&self.ee, &self.oe);
        let cost = if ratio < 1.0 {
            format!(
                "As in the report, the optimal input has the lower cost: {ratio:.4} of the conventional input's (report: 21.0126 / 87.1188 = 0.2412)."
            )
        } else {
            format!(
                "Unlike the report, the optimal input does not have the lower cost ({ratio:.4} of the conventional input's)."
            )
        };
        let err = |name: &str, m: &(MethodSummary, MethodSummary)| {
            let (o, c) = (m.0.avg_error, m.1.avg_error);
            if o < c {
                format!("with {name} its average error is lower, {o:.4} against {c:.4} ({:.2}x)", c / o)
            } else {
                format!("with {name} its average error is NOT lower, {o:.4} against {c:.4}")
            }
        };
        format!(
            "**What agrees.** {cost} Also as in the report, {}; {} (report, equation error: 4.5878 against 6.2318, 1.36x).",
            err("equation error", ee),
            err("output error", oe)
        )
    }

    /// The paragraph of assumptions and agreement.
    pub fn paragraph(&self) -> String {
        let d = &self.designs;
        let ratio = d.optimal.cost / d.conventional.cost;
        let stages: Vec<String> = d
            .result
            .stages
            .iter()
            .map(|s| match &s.decision {
                Some(x) => format!(
                    "{:.1} s at {:.2} g/s, amplitude {:.3} kg, fore {}, aft {}",
                    x.duration,
                    x.rate * 1e3,
                    x.amplitude,
                    format!("{:?}", x.fore).to_lowercase(),
                    format!("{:?}", x.aft).to_lowercase()
                ),
                None => {
                    let c = &s.stage;
                    format!(
                        "{:.1} s at {:.2} g/s, fore command {:.3} kg, aft command {:.3} kg",
                        c.duration,
                        c.rate * 1e3,
                        c.fore_cmd,
                        c.aft_cmd
                    )
                }
            })
            .collect();
        format!(
            "**Assumptions.** The report's glider (m_f1 = 5, m_f3 = 70, m_h = 40, mbar = 9, m = 50 kg, J2 = 12 kg m^2, \
             rP3 = 0.05 m) with its engines assumed at +-0.5 m (1 kg each); every run starts from the exact steady \
             glide at xi = -30 deg, V = 0.4 m/s (alpha = 1.6254 deg, theta = -28.37 deg; the report's theta = -27.43 deg \
             is inconsistent with its own alpha); outputs (Omega2, v1, v3) sampled every 1 s with white Gaussian noise \
             of standard deviations 1e-3 rad/s, 5e-3 m/s, 5e-3 m/s (assumed: the report gives neither noise nor \
             sample rate); {} seeded experiments per input; A-optimal criterion sum_i (F^-1)_ii / max(|K_i|, 1)^2. \
             The optimal design ({:.0} s; {}) and the conventional yo-yo between the +-30 deg trims (one climb and one dive) over the same \
             duration come from `glider design` on the report's grid (`[search] space = \"report-grid\"`).\n\n\
             {}\n\n\
             **What does not, and why.** The absolute costs and errors cannot match: they scale with the noise \
             variance, the sample rate and the differentiator, none of which the report states, and its design \
             grid was searched by its own DP. The report's equation-error estimates are biased by several percent \
             (K_L 113.6 against 132.5), which points to noisy numerical derivatives; equation error has two \
             sources of bias, the differentiated noise and the noise in its regressors (alpha and V come from the \
             noisy v1, v3: an errors-in-variables bias that shrinks the slopes). This project's equation error \
             uses a smoothing local-polynomial differentiator; its bias is real and shows in the error column, \
             while output error, the maximum-likelihood method, is unbiased to within its Monte Carlo standard \
             error and its reported standard errors match the Cramer-Rao bounds (both checked over 200 runs in the \
             test suite). The report's standard errors (e.g. 3.21e-6 for K_D0, with an error of 8.2e-3) are far \
             below its own errors, so they cannot be standard errors of its estimates; ours are, and can be \
             compared with the spread of the runs given below each table.",
            self.runs,
            d.optimal.duration,
            stages.join("; "),
            self.agreement(ratio),
        )
    }
}
