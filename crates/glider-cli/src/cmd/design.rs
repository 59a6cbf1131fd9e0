//! `glider design`: the optimal input by dynamic programming over stages and gradient
//! refinement, and the conventional yo-yo baseline over the same duration.
use crate::common::{Outputs, ParamsArg, print_json};
use crate::observe::{InitialArg, ObserveArgs, parse_parameters};
use anyhow::{Context, Result};
use dp_optimizer::{
    DesignConfig, DesignReport, DesignResult, Observation, Prior, RobustOptions, design_observed, design_robust,
    schedule_rows,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::{Value, json};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

/// Flags of `glider design`.
#[derive(Debug, clap::Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example:\n  glider design --params params/report-glider.toml --out-optimal opt.csv --out-conventional conv.csv --json\n\n\
The configuration file (TOML; every key optional; examples/design.toml lists them with their\n\
defaults) has the sections [bounds] command_range_kg, min_rate_g_per_s, max_rate_g_per_s,\n\
min_stage_s, max_stage_s (the default, physical problem); [grid] stages and the report's grid\n\
rates_g_per_s, amplitudes_kg, durations_s (with [search] space = \"report-grid\");\n\
[constraints] max_abs_alpha_deg, min_depth_m, max_depth_m, max_duration_s, monitor_interval_s;\n\
[search] space, grid_commands, grid_rates, grid_stage_times, children, starts, polish_sweeps,\n\
beam_width, criterion, search_rtol, final_rtol, refine, refine_iterations, threads;\n\
[experiment] sample_interval_s, noise, glide_angle_deg, speed; [conventional] half_periods,\n\
rate_g_per_s.\n\
`glider fisher` on the written schedules reproduces the reported costs (give it the same\n\
--outputs, --noise, --initial-state, --initial-depth and --estimate). For a real sensor set:\n  \
glider design --outputs theta,depth,speed --noise 2e-3,0.02,0.01 --initial-state trim --out-optimal opt.csv"
)]
pub struct Args {
    #[command(flatten)]
    params: ParamsArg,
    /// Design configuration (TOML). Default: the physical problem (per-engine commands within
    /// trim +- 0.5 kg and [0, capacity], 3-6 g/s, 40-60 s stages, 4 stages, |alpha| < 20 deg).
    #[arg(long, value_name = "design.toml")]
    config: Option<PathBuf>,
    /// Where to write the optimal schedule (CSV).
    #[arg(long, value_name = "opt.csv")]
    out_optimal: Option<PathBuf>,
    /// Where to write the conventional schedule (CSV).
    #[arg(long, value_name = "conv.csv")]
    out_conventional: Option<PathBuf>,
    #[command(flatten)]
    observe: ObserveArgs,
    /// Noise standard deviations, one per output of --outputs, in its units (default for
    /// omega2,v1,v3: (experiment) noise of the configuration; required for other outputs).
    #[arg(long, value_name = "S1,S2,...", allow_hyphen_values = true)]
    noise: Option<String>,
    /// How the state at t = 0 is defined: known (the configuration's steady glide,
    /// independent of the parameters), trim (the steady glide of its fills for the current
    /// parameters) or estimate (Omega2, v1, v3, theta at t = 0 unknown).
    #[arg(long, value_enum, default_value_t = InitialArg::Known)]
    initial_state: InitialArg,
    /// The parameters the experiment is designed to estimate, comma separated.
    #[arg(long, value_name = "LIST", default_value = "k_l0,k_l,k_d0,k_d,k_m0,k_m")]
    estimate: String,
    /// Robust design: a prior of the coefficients, either a TOML file (`relative_sd = 0.2`
    /// for every estimated coefficient, and/or tables `[k_l]` with `mean` (default: the
    /// --params value) and `sd`), the fit.toml of `glider identify --out-params` (its values
    /// as means, its `[std_error]` as standard deviations) or the JSON of `glider identify
    /// --json` (its estimates as means, its standard errors as standard deviations). The criterion becomes the mean over
    /// coefficient samples (expected A-optimality); the output reports mean, worst sample and
    /// nominal cost of the robust and of the nominal design.
    #[arg(long, value_name = "prior.toml")]
    prior: Option<PathBuf>,
    /// Coefficient samples of the reported mean and worst costs (with --prior; at most 10,000).
    #[arg(long, value_name = "N", default_value_t = 100)]
    prior_samples: usize,
    /// Coefficient samples of the criterion the refinement minimises (with --prior): 0 (the
    /// default) uses the prior's 2d cubature points (mean +- sqrt(d) sd along each of the d
    /// uncertain coefficients, exact for cubic polynomials); M > 0 draws M random samples after
    /// and independently of the reported ones. Each costs one propagation per variable.
    #[arg(long, value_name = "M", default_value_t = 0)]
    prior_search_samples: usize,
    /// Seed of the coefficient samples (with --prior).
    #[arg(long, value_name = "SEED", default_value_t = 1)]
    seed: u64,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    json: bool,
}

/// The prior of `--prior`: a TOML prior file or the JSON of `glider identify --json`.
fn read_prior(
    path: &std::path::Path,
    vehicle: &glider_model::VehicleFile,
    estimated: &[glider_model::Parameter],
) -> Result<Prior> {
    let source = path.display().to_string();
    let text = ballast_actuator::read_text(path).with_context(|| format!("{source}: cannot read the prior"))?;
    if text.trim_start().starts_with('{') {
        let v: Value = serde_json::from_str(&text).with_context(|| format!("{source}: not valid JSON"))?;
        let list = |key: &str| -> Result<Vec<Value>> {
            v.get(key).and_then(Value::as_array).cloned().with_context(|| {
                format!("{source}: no list `{key}` (the JSON of `glider identify --json` has parameters, estimate, std_error)")
            })
        };
        let names: Vec<String> = list("parameters")?.iter().map(|x| x.as_str().unwrap_or("").to_string()).collect();
        let number = |x: &Value| x.as_f64().unwrap_or(f64::NAN);
        let mean: Vec<f64> = list("estimate")?.iter().map(number).collect();
        let sd: Vec<f64> = list("std_error")?.iter().map(number).collect();
        return Ok(Prior::from_estimates(&names, &mean, &sd, &source)?);
    }
    // A vehicle file with a [std_error] section (`glider identify --out-params`): its values
    // as means, its standard errors as standard deviations. A file with a [vehicle] or
    // [std_error] table is read as one, so its own errors are reported (not as a prior's).
    let tables: Option<toml::Table> = text.parse().ok();
    let is_vehicle = tables.is_some_and(|t| t.contains_key("vehicle") || t.contains_key("std_error"));
    if is_vehicle {
        let fit = glider_model::VehicleFile::from_toml_str(&text, &source)?;
        let Some(se) = &fit.std_error else {
            anyhow::bail!(
                "{source}: a vehicle file without a [std_error] section is no prior (give the fit of `glider identify \
                 --out-params`, its --json, or a prior file)"
            );
        };
        let names: Vec<String> = se.keys().cloned().collect();
        let mean: Vec<f64> = names
            .iter()
            .map(|n| n.parse::<glider_model::Parameter>().map(|p| p.get(&fit.vehicle, &fit.hydrodynamics)))
            .collect::<Result<_, _>>()?;
        let sd: Vec<f64> = se.values().copied().collect();
        return Ok(Prior::from_estimates(&names, &mean, &sd, &source)?);
    }
    Ok(Prior::from_toml_str(&text, &source, vehicle, estimated)?)
}

/// The JSON of one design over the prior.
fn prior_json(d: &DesignResult, c: &dp_optimizer::PriorCosts) -> Value {
    json!({"mean": c.mean, "worst": c.worst, "nominal": c.nominal, "duration": d.duration,
           "schedule": schedule_rows(&d.schedule), "max_abs_alpha_deg": d.max_abs_alpha_deg})
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    let mut outputs = Outputs::plan(&[
        ("--out-optimal", a.out_optimal.as_ref()),
        ("--out-conventional", a.out_conventional.as_ref()),
    ])?;
    let file = a.params.load()?;
    let cfg = match &a.config {
        Some(p) => DesignConfig::from_path(p)?,
        None => DesignConfig::default(),
    };
    let started = Instant::now();
    let quiet = a.json && !std::io::stdout().is_terminal();
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} candidates, {elapsed} (eta {eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message("designing");
    let shown = Mutex::new(false);
    let progress = |done: usize, total: usize| {
        if quiet {
            return;
        }
        if let Ok(mut s) = shown.lock()
            && !*s
            && started.elapsed().as_secs_f64() > 1.0
        {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            *s = true;
        }
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let output_set = a.observe.output_set()?;
    let sensors =
        if output_set.is_report() && a.noise.is_none() { None } else { Some(a.observe.sensors(a.noise.as_deref())?) };
    let obs = Observation {
        sensors,
        initial: a.initial_state.into(),
        initial_depth: a.observe.depth()?,
        parameters: Some(parse_parameters("--estimate", &a.estimate)?),
    };
    let robust = match &a.prior {
        Some(path) => {
            let estimated = obs.parameters.clone().unwrap_or_default();
            let prior = read_prior(path, &file, &estimated)?;
            for (flag, n) in [("--prior-samples", a.prior_samples), ("--prior-search-samples", a.prior_search_samples)]
            {
                if n > dp_optimizer::MAX_PRIOR_SAMPLES {
                    anyhow::bail!("{flag} {n}: at most {}", dp_optimizer::MAX_PRIOR_SAMPLES);
                }
            }
            let opts = RobustOptions { samples: a.prior_samples, search_samples: a.prior_search_samples, seed: a.seed };
            Some((design_robust(&file, &cfg, &obs, &prior, &opts, &progress)?, prior))
        }
        None => None,
    };
    let (opt, conv) = match &robust {
        Some((r, _)) => (r.robust.clone(), r.conventional.clone()),
        None => design_observed(&file, &cfg, &obs, &progress)?,
    };
    bar.finish_and_clear();
    if a.out_optimal.is_some() {
        outputs.put("--out-optimal", opt.schedule.to_csv_string().into_bytes());
    }
    if a.out_conventional.is_some() {
        outputs.put("--out-conventional", conv.schedule.to_csv_string().into_bytes());
    }
    outputs.commit()?;
    let stages: Vec<Value> = opt
        .stages
        .iter()
        .map(|s| {
            let c = &s.stage;
            let mut v = json!({"duration_s": c.duration, "rate_g_per_s": c.rate * 1e3,
                               "fore_cmd_kg": c.fore_cmd, "aft_cmd_kg": c.aft_cmd});
            if let Some(d) = &s.decision {
                v["amplitude_kg"] = json!(d.amplitude);
                v["fore"] = json!(d.fore.to_string());
                v["aft"] = json!(d.aft.to_string());
            }
            v
        })
        .collect();
    let mut out = serde_json::to_value(DesignReport::new(&cfg, &obs, &opt, &conv))?;
    out["stages"] = Value::Array(stages);
    out["elapsed_s"] = json!(started.elapsed().as_secs_f64());
    out["search_s"] = json!(opt.timings.0);
    out["refine_s"] = json!(opt.timings.1);
    if let Some((r, prior)) = &robust {
        let entries: Vec<Value> = prior
            .entries
            .iter()
            .map(|e| json!({"parameter": e.parameter.to_string(), "mean": e.mean, "sd": e.sd}))
            .collect();
        out["robust"] = json!({
            "prior": entries,
            "samples": a.prior_samples, "search_samples": a.prior_search_samples, "seed": a.seed,
            "robust_design": prior_json(&r.robust, &r.robust_costs),
            "nominal_design": prior_json(&r.nominal, &r.nominal_costs),
        });
    }
    if a.json {
        return print_json(&out);
    }
    if let Some((r, _)) = &robust {
        outln!("over {} prior samples (seed {}):      mean          worst         nominal", a.prior_samples, a.seed)?;
        for (name, c) in [("robust design ", &r.robust_costs), ("nominal design", &r.nominal_costs)] {
            outln!("  {name}              {:.6e}  {:.6e}  {:.6e}", c.mean, c.worst, c.nominal)?;
        }
    }
    outln!(
        "criterion {}: optimal {:.6e}, conventional {:.6e} (ratio {:.4})",
        cfg.search.criterion,
        opt.cost,
        conv.cost,
        opt.cost / conv.cost
    )?;
    outln!(
        "duration {} s, max |alpha| {:.4} deg, constraints {}",
        (opt.duration * 1e6).round() / 1e6,
        opt.max_abs_alpha_deg,
        if opt.constraints_ok { "ok" } else { "VIOLATED" }
    )?;
    for (k, s) in opt.stages.iter().enumerate() {
        let c = &s.stage;
        match &s.decision {
            Some(d) => outln!(
                "  stage {}: {:.2} s, amplitude {:.4} kg, rate {:.3} g/s, fore {}, aft {}",
                k + 1,
                c.duration,
                d.amplitude,
                c.rate * 1e3,
                d.fore,
                d.aft
            )?,
            None => outln!(
                "  stage {}: {:.2} s, rate {:.3} g/s, fore command {:.4} kg, aft command {:.4} kg",
                k + 1,
                c.duration,
                c.rate * 1e3,
                c.fore_cmd,
                c.aft_cmd
            )?,
        }
    }
    outln!("{} candidates evaluated in {:.2} s", opt.evaluations, started.elapsed().as_secs_f64())?;
    Ok(())
}
