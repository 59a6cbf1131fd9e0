//! `glider design`: the optimal input by dynamic programming over stages and gradient
//! refinement, and the conventional yo-yo baseline over the same duration.
use crate::common::{Outputs, ParamsArg, print_json};
use crate::observe::{InitialArg, ObserveArgs, parse_parameters};
use anyhow::Result;
use dp_optimizer::{DesignConfig, DesignReport, Observation, design_observed};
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
The configuration file (TOML; every key optional, defaults = the report's grid) has the sections\n\
[grid] stages, rates_g_per_s, amplitudes_kg, durations_s; [constraints] max_abs_alpha_deg,\n\
min_depth_m, max_depth_m, max_duration_s, monitor_interval_s; [search] beam_width, criterion,\n\
search_rtol, final_rtol, refine, refine_iterations, threads; [experiment] sample_interval_s,\n\
noise, glide_angle_deg, speed; [conventional] half_periods, rate_g_per_s.\n\
`glider fisher` on the written schedules reproduces the reported costs (give it the same\n\
--outputs, --noise, --initial-state, --initial-depth and --estimate). For a real sensor set:\n  \
glider design --outputs theta,depth,speed --noise 2e-3,0.02,0.01 --initial-state trim --out-optimal opt.csv"
)]
pub struct Args {
    #[command(flatten)]
    params: ParamsArg,
    /// Design configuration (TOML). Default: the report's grid and constraints.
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
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    json: bool,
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
    let (opt, conv) = design_observed(&file, &cfg, &obs, &progress)?;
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
            let d = &s.decision;
            json!({"duration_s": d.duration, "amplitude_kg": d.amplitude, "rate_g_per_s": d.rate * 1e3,
                   "fore": d.fore.to_string(), "aft": d.aft.to_string()})
        })
        .collect();
    let mut out = serde_json::to_value(DesignReport::new(&cfg, &obs, &opt, &conv))?;
    out["stages"] = Value::Array(stages);
    out["elapsed_s"] = json!(started.elapsed().as_secs_f64());
    out["search_s"] = json!(opt.timings.0);
    out["refine_s"] = json!(opt.timings.1);
    if a.json {
        return print_json(&out);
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
        let d = &s.decision;
        outln!(
            "  stage {}: {:.2} s, amplitude {:.4} kg, rate {:.3} g/s, fore {}, aft {}",
            k + 1,
            d.duration,
            d.amplitude,
            d.rate * 1e3,
            d.fore,
            d.aft
        )?;
    }
    outln!("{} candidates evaluated in {:.2} s", opt.evaluations, started.elapsed().as_secs_f64())?;
    Ok(())
}
