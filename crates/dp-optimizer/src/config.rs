//! The design configuration (`design.toml`): the physical problem's bounds, the report's grid,
//! constraints, search, experiment and the conventional baseline. Every key is optional; the
//! defaults are the physical problem of the report's glider (`search.space = "physical"`); the
//! report's narrow grid is `search.space = "report-grid"`.
use crate::{Criterion, DesignError, Keyword, Space};
use sensitivity::MAX_SAMPLES;
use serde::Deserialize;
use std::path::Path;

/// The number of stages and the report's decision grid of one stage (report Fig. 6), which
/// the search uses with `search.space = "report-grid"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Grid {
    /// Number of stages (both search spaces).
    pub stages: usize,
    /// Maximum pumping rates [g/s].
    pub rates_g_per_s: Vec<f64>,
    /// Command amplitudes relative to the trim fills (kg).
    pub amplitudes_kg: Vec<f64>,
    /// Stage times (s).
    pub durations_s: Vec<f64>,
}

impl Default for Grid {
    fn default() -> Self {
        Self {
            stages: 4,
            rates_g_per_s: vec![3.0, 4.0, 5.0, 6.0],
            amplitudes_kg: vec![0.1, 0.2, 0.3, 0.4, 0.5],
            durations_s: vec![40.0, 50.0, 60.0],
        }
    }
}

/// The physical problem (`search.space = "physical"`): per stage, each engine's command
/// anywhere within `command_range_kg` of its trim fill and within `0..=capacity` (a command at
/// 0 or at capacity is legal), one pumping rate and one stage time within their bounds.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Bounds {
    /// Largest command offset from the trim fill, per engine (kg) (`a_max`).
    pub command_range_kg: f64,
    /// Slowest maximum pumping rate (g/s).
    pub min_rate_g_per_s: f64,
    /// Fastest maximum pumping rate (g/s).
    pub max_rate_g_per_s: f64,
    /// Shortest stage (s).
    pub min_stage_s: f64,
    /// Longest stage (s).
    pub max_stage_s: f64,
}

impl Default for Bounds {
    fn default() -> Self {
        Self {
            command_range_kg: 0.5,
            min_rate_g_per_s: 3.0,
            max_rate_g_per_s: 6.0,
            min_stage_s: 40.0,
            max_stage_s: 60.0,
        }
    }
}

/// Constraints every returned design satisfies.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Constraints {
    /// Largest |angle of attack| over the run (deg).
    pub max_abs_alpha_deg: f64,
    /// Shallowest depth allowed (m) (z is positive down; the run starts at z = 0 m).
    pub min_depth_m: Option<f64>,
    /// Deepest depth allowed (m).
    pub max_depth_m: Option<f64>,
    /// Longest total duration (s).
    pub max_duration_s: Option<f64>,
    /// Interval of the monitoring grid on which alpha and depth are checked between samples (s).
    pub monitor_interval_s: f64,
    /// Margin kept below `max_abs_alpha_deg` on the monitoring grid (deg): between grid points
    /// |alpha| can exceed its sampled maximum by at most |alpha''| dt^2 / 8, about 0.006 deg for
    /// |alpha''| < 0.35 rad/s^2 and dt = 0.05 s, so 0.01 deg keeps the limit for any re-simulation.
    pub alpha_margin_deg: f64,
}

impl Default for Constraints {
    fn default() -> Self {
        Self {
            max_abs_alpha_deg: 20.0,
            min_depth_m: None,
            max_depth_m: None,
            max_duration_s: None,
            monitor_interval_s: 0.05,
            alpha_margin_deg: 0.01,
        }
    }
}

/// How the search is run.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SearchConfig {
    /// `physical` (the problem of `[bounds]`) or `report-grid` (the report's grid of `[grid]`).
    pub space: Keyword<Space>,
    /// Physical space: grid points of each engine's command offset over `-a_max..=a_max` in
    /// the search (commands beyond `0..capacity` saturate at the bound).
    pub grid_commands: usize,
    /// Physical space: grid points of the rate over its bounds in the search.
    pub grid_rates: usize,
    /// Physical space: grid points of the stage time over its bounds in the search.
    pub grid_stage_times: usize,
    /// Physical space: finalists of the search refined (multi-start, in parallel).
    pub starts: usize,
    /// Physical space: most continuations of one partial design kept in the beam (0: no limit).
    pub children: usize,
    /// Physical space: most sweeps of the compass search that finishes the best refined design.
    pub polish_sweeps: usize,
    /// Partial designs kept per stage.
    pub beam_width: usize,
    /// Design criterion: `a_optimal`, `d_optimal` or `e_optimal`.
    pub criterion: Keyword<Criterion>,
    /// Relative tolerance of the integration during the search (final costs use `final_rtol`).
    pub search_rtol: f64,
    /// Relative tolerance of the final evaluation.
    pub final_rtol: f64,
    /// Gradient refinement after the search.
    pub refine: bool,
    /// Iterations of the gradient refinement.
    pub refine_iterations: usize,
    /// Threads (0: all cores). The result does not depend on it.
    pub threads: usize,
}

impl Default for SearchConfig {
    fn default() -> Self {
        Self {
            space: Space::Physical.into(),
            grid_commands: 5,
            grid_rates: 2,
            grid_stage_times: 3,
            starts: 2,
            children: 1,
            polish_sweeps: 12,
            beam_width: 12,
            criterion: Criterion::AOptimal.into(),
            search_rtol: 1e-6,
            final_rtol: 1e-8,
            refine: true,
            refine_iterations: 15,
            threads: 0,
        }
    }
}

/// The experiment the design is for.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExperimentConfig {
    /// Sample interval [s].
    pub sample_interval_s: f64,
    /// Noise standard deviations of (Omega2, v1, v3).
    pub noise: [f64; 3],
    /// Initial glide-path angle [deg].
    pub glide_angle_deg: f64,
    /// Initial speed [m/s].
    pub speed: f64,
}

impl Default for ExperimentConfig {
    fn default() -> Self {
        Self { sample_interval_s: 1.0, noise: [1e-3, 5e-3, 5e-3], glide_angle_deg: -30.0, speed: 0.4 }
    }
}

/// The conventional baseline: a yo-yo between the dive and the climb trim.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConventionalConfig {
    /// Number of half periods (dive or climb) over the design's duration.
    pub half_periods: usize,
    /// Pumping rate [g/s].
    pub rate_g_per_s: f64,
}

impl Default for ConventionalConfig {
    fn default() -> Self {
        Self { half_periods: 2, rate_g_per_s: 6.0 }
    }
}

/// The most search threads per available core (`search.threads`): more only adds switching.
pub const MAX_THREADS_PER_CORE: usize = 4;
/// The most partial designs kept per stage (`search.beam_width`).
pub const MAX_BEAM_WIDTH: usize = 1000;
/// The most entries of each list of `[grid]`.
pub const MAX_GRID_LIST: usize = 100;
/// The most candidate runs of a search, legal decisions x (1 + (stages - 1) x beam_width): a
/// million runs take about two minutes on two cores (the report's grid takes 5328).
pub const MAX_CANDIDATES: f64 = 1e6;
/// The most gradient iterations of the refinement (`search.refine_iterations`; each costs about
/// a dozen Fisher propagations).
pub const MAX_REFINE_ITERATIONS: usize = 1000;
/// The most half periods of the conventional baseline (`conventional.half_periods`).
pub const MAX_HALF_PERIODS: usize = 1000;
/// The most finalists refined (`search.starts`).
pub const MAX_STARTS: usize = 64;
/// The most grid points per variable of the physical search (`search.grid_commands`,
/// `search.grid_rates`, `search.grid_stage_times`).
pub const MAX_GRID_POINTS: usize = 50;
/// The tightest integration tolerance accepted (`search.search_rtol`, `search.final_rtol`):
/// below it the 8th-order integrator's error test asks for more than the rounding of a double
/// allows.
pub const MIN_RTOL: f64 = 1e-13;

/// The whole `design.toml`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DesignConfig {
    /// `[bounds]`.
    pub bounds: Bounds,
    /// `[grid]`.
    pub grid: Grid,
    /// `[constraints]`.
    pub constraints: Constraints,
    /// `[search]`.
    pub search: SearchConfig,
    /// `[experiment]`.
    pub experiment: ExperimentConfig,
    /// `[conventional]`.
    pub conventional: ConventionalConfig,
    /// Where it was read from (for messages; empty for a configuration built in code).
    #[serde(skip)]
    pub source: String,
}

impl DesignConfig {
    /// Parses and validates TOML text; `source` names the file in errors.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self, DesignError> {
        let mut c: DesignConfig = toml::from_str(text).map_err(|e| DesignError::Config {
            file: source.into(),
            message: glider_model::params::toml_message(&e, text),
        })?;
        c.source = source.into();
        c.validate(source)?;
        Ok(c)
    }

    /// The file the configuration was read from, or `<config>` for one built in code.
    pub fn source_name(&self) -> &str {
        if self.source.is_empty() { "<config>" } else { &self.source }
    }

    /// The search space of `search.space` (validated: anything else is refused on reading).
    pub fn space(&self) -> Space {
        self.search.space.known().copied().unwrap_or(Space::Physical)
    }

    /// The shortest and longest stage time of the search space (s).
    pub fn stage_time_range(&self) -> (f64, f64) {
        match self.space() {
            Space::Physical => (self.bounds.min_stage_s, self.bounds.max_stage_s),
            Space::ReportGrid => {
                let d = &self.grid.durations_s;
                (d.iter().copied().fold(f64::INFINITY, f64::min), d.iter().copied().fold(0.0, f64::max))
            }
        }
    }

    /// Decisions of one stage in the search, before removing illegal or duplicate ones.
    pub fn decisions_per_stage(&self) -> f64 {
        let (g, s) = (&self.grid, &self.search);
        match self.space() {
            Space::Physical => (s.grid_commands * s.grid_commands * s.grid_rates * s.grid_stage_times) as f64,
            Space::ReportGrid => 4.0 * (g.rates_g_per_s.len() * g.amplitudes_kg.len() * g.durations_s.len()) as f64,
        }
    }

    /// Reads a configuration file.
    pub fn from_path(path: &Path) -> Result<Self, DesignError> {
        let source = path.display().to_string();
        let text = ballast_actuator::read_text(path)
            .map_err(|e| DesignError::Config { file: source.clone(), message: e.to_string() })?;
        Self::from_toml_str(&text, &source)
    }

    /// Checks every value.
    pub fn validate(&self, file: &str) -> Result<(), DesignError> {
        let bad = |field: &str, value: String, reason: &str| DesignError::Invalid {
            file: file.into(),
            field: field.into(),
            value,
            reason: reason.into(),
        };
        // Every number is finite (an infinite or NaN value would pass some range checks).
        let (c, e, cv, s) = (&self.constraints, &self.experiment, &self.conventional, &self.search);
        let optional = |v: Option<f64>| v.unwrap_or(0.0);
        for (field, v) in [
            ("constraints.max_abs_alpha_deg", c.max_abs_alpha_deg),
            ("constraints.min_depth_m", optional(c.min_depth_m)),
            ("constraints.max_depth_m", optional(c.max_depth_m)),
            ("constraints.max_duration_s", optional(c.max_duration_s)),
            ("constraints.monitor_interval_s", c.monitor_interval_s),
            ("constraints.alpha_margin_deg", c.alpha_margin_deg),
            ("search.search_rtol", s.search_rtol),
            ("search.final_rtol", s.final_rtol),
            ("experiment.sample_interval_s", e.sample_interval_s),
            ("experiment.glide_angle_deg", e.glide_angle_deg),
            ("experiment.speed", e.speed),
            ("conventional.rate_g_per_s", cv.rate_g_per_s),
            ("bounds.command_range_kg", self.bounds.command_range_kg),
            ("bounds.min_rate_g_per_s", self.bounds.min_rate_g_per_s),
            ("bounds.max_rate_g_per_s", self.bounds.max_rate_g_per_s),
            ("bounds.min_stage_s", self.bounds.min_stage_s),
            ("bounds.max_stage_s", self.bounds.max_stage_s),
        ] {
            if !v.is_finite() {
                return Err(bad(field, v.to_string(), "must be a finite number"));
            }
        }
        let g = &self.grid;
        if !(1..=12).contains(&g.stages) {
            return Err(bad("grid.stages", g.stages.to_string(), "must be between 1 and 12"));
        }
        for (field, list) in [
            ("grid.rates_g_per_s", &g.rates_g_per_s),
            ("grid.amplitudes_kg", &g.amplitudes_kg),
            ("grid.durations_s", &g.durations_s),
        ] {
            if list.len() > MAX_GRID_LIST {
                return Err(bad(
                    field,
                    format!("a list of {} numbers", list.len()),
                    &format!("must have at most {MAX_GRID_LIST} entries"),
                ));
            }
            if list.is_empty() || list.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(bad(field, format!("{list:?}"), "must be a non-empty list of positive numbers"));
            }
        }
        if let Keyword::Unknown(word) = &s.space {
            return Err(bad("search.space", word.clone(), "must be physical or report-grid"));
        }
        self.validate_bounds(file)?;
        if !(c.max_abs_alpha_deg > 0.0 && c.max_abs_alpha_deg < 90.0) {
            return Err(bad("constraints.max_abs_alpha_deg", c.max_abs_alpha_deg.to_string(), "must be in (0, 90)"));
        }
        if let (Some(a), Some(b)) = (c.min_depth_m, c.max_depth_m)
            && a >= b
        {
            return Err(bad("constraints.min_depth_m", a.to_string(), &format!("must be below max_depth_m = {b}")));
        }
        if let Some(d) = c.max_duration_s
            && !(d > 0.0)
        {
            return Err(bad("constraints.max_duration_s", d.to_string(), "must be positive"));
        }
        // Every design has grid.stages stages of one of grid.durations_s each (report grid) or
        // within bounds.min_stage_s..=bounds.max_stage_s (physical).
        let (shortest_stage, longest_stage) = self.stage_time_range();
        let shortest_key = if self.space() == Space::Physical { "bounds.min_stage_s" } else { "min(grid.durations_s)" };
        let shortest = g.stages as f64 * shortest_stage;
        let longest = c.max_duration_s.unwrap_or(f64::INFINITY).min(g.stages as f64 * longest_stage);
        if let Some(d) = c.max_duration_s
            && shortest > d + 1e-9
        {
            // No schedule of the grid fits: no feasible design (the search's own verdict, given
            // up front and with the numbers).
            return Err(DesignError::Infeasible {
                reason: format!(
                    "{file}: constraints.max_duration_s = {d}: shorter than the shortest possible schedule, grid.stages x {shortest_key} = {} x {shortest_stage} s = {shortest} s: must be at least {shortest} s",
                    g.stages
                ),
            });
        }
        if !(c.alpha_margin_deg >= 0.0 && c.alpha_margin_deg < c.max_abs_alpha_deg) {
            return Err(bad(
                "constraints.alpha_margin_deg",
                c.alpha_margin_deg.to_string(),
                "must be in [0, max_abs_alpha_deg)",
            ));
        }
        if !(c.monitor_interval_s > 0.0) {
            return Err(bad("constraints.monitor_interval_s", c.monitor_interval_s.to_string(), "must be positive"));
        }
        if !(longest / c.monitor_interval_s <= MAX_SAMPLES as f64) {
            return Err(bad(
                "constraints.monitor_interval_s",
                c.monitor_interval_s.to_string(),
                &format!(
                    "the longest possible schedule ({longest} s) would have more than {MAX_SAMPLES} monitoring points: must be at least {} s",
                    longest / MAX_SAMPLES as f64
                ),
            ));
        }
        if !(1..=MAX_BEAM_WIDTH).contains(&s.beam_width) {
            return Err(bad("search.beam_width", s.beam_width.to_string(), &format!("must be 1 to {MAX_BEAM_WIDTH}")));
        }
        // Checked in floating point: the product of the counts may overflow.
        let decisions = self.decisions_per_stage();
        let candidates = decisions * (1.0 + (g.stages - 1) as f64 * s.beam_width as f64);
        if candidates > MAX_CANDIDATES {
            return Err(bad(
                "search.beam_width",
                s.beam_width.to_string(),
                &format!(
                    "the search would run up to {candidates:e} candidates ({decisions} decisions per stage x (1 + {} stages x beam_width)), more than the limit of {MAX_CANDIDATES:e}: use a smaller beam or grid",
                    g.stages - 1
                ),
            ));
        }
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let max_threads = MAX_THREADS_PER_CORE * cores;
        if s.threads > max_threads {
            return Err(bad(
                "search.threads",
                s.threads.to_string(),
                &format!(
                    "must be at most {max_threads} ({MAX_THREADS_PER_CORE} x the {cores} available cores; 0 uses all cores)"
                ),
            ));
        }
        if s.refine_iterations > MAX_REFINE_ITERATIONS {
            return Err(bad(
                "search.refine_iterations",
                s.refine_iterations.to_string(),
                &format!("must be at most {MAX_REFINE_ITERATIONS}"),
            ));
        }
        if let Keyword::Unknown(word) = &s.criterion {
            return Err(bad("search.criterion", word.clone(), "must be a_optimal, d_optimal or e_optimal"));
        }
        for (field, v) in [("search.search_rtol", s.search_rtol), ("search.final_rtol", s.final_rtol)] {
            if !(MIN_RTOL..1e-2).contains(&v) {
                return Err(bad(
                    field,
                    format!("{v:e}"),
                    &format!(
                        "must be in [{MIN_RTOL:e}, 1e-2) (a tighter tolerance asks for more than the rounding of a double allows)"
                    ),
                ));
            }
        }
        if s.polish_sweeps > MAX_REFINE_ITERATIONS {
            return Err(bad(
                "search.polish_sweeps",
                s.polish_sweeps.to_string(),
                &format!("must be at most {MAX_REFINE_ITERATIONS}"),
            ));
        }
        if !(1..=MAX_STARTS).contains(&s.starts) {
            return Err(bad("search.starts", s.starts.to_string(), &format!("must be 1 to {MAX_STARTS}")));
        }
        if !(e.sample_interval_s.is_finite() && e.sample_interval_s > 0.0) {
            return Err(bad("experiment.sample_interval_s", e.sample_interval_s.to_string(), "must be positive"));
        }
        if e.sample_interval_s > shortest + 1e-9 {
            return Err(bad(
                "experiment.sample_interval_s",
                e.sample_interval_s.to_string(),
                &format!(
                    "must be at most the shortest possible schedule, grid.stages x {shortest_key} = {shortest} s (a shorter run would hold no sample)"
                ),
            ));
        }
        if !(longest / e.sample_interval_s <= MAX_SAMPLES as f64) {
            return Err(bad(
                "experiment.sample_interval_s",
                e.sample_interval_s.to_string(),
                &format!(
                    "the longest possible schedule ({longest} s) would have more than {MAX_SAMPLES} samples: must be at least {} s",
                    longest / MAX_SAMPLES as f64
                ),
            ));
        }
        if let Err(err) = sensitivity::NoiseModel::new(e.noise) {
            let reason = match err {
                sensitivity::SensitivityError::Invalid { value, reason, .. } => format!("{value}: {reason}"),
                other => other.to_string(),
            };
            return Err(bad("experiment.noise", format!("{:?}", e.noise), &reason));
        }
        if !(e.glide_angle_deg.is_finite() && e.glide_angle_deg != 0.0 && e.glide_angle_deg.abs() < 90.0) {
            return Err(bad(
                "experiment.glide_angle_deg",
                e.glide_angle_deg.to_string(),
                "must be in (-90, 0) or (0, 90) deg (a steady glide is neither level nor vertical)",
            ));
        }
        if !(e.speed.is_finite() && e.speed > 0.0) {
            return Err(bad("experiment.speed", e.speed.to_string(), "must be a positive speed in m/s"));
        }
        if !(1..=MAX_HALF_PERIODS).contains(&cv.half_periods) {
            return Err(bad(
                "conventional.half_periods",
                cv.half_periods.to_string(),
                &format!("must be 1 to {MAX_HALF_PERIODS} (the number of dives and climbs of the baseline)"),
            ));
        }
        if !(cv.rate_g_per_s.is_finite() && cv.rate_g_per_s > 0.0) {
            return Err(bad(
                "conventional.rate_g_per_s",
                cv.rate_g_per_s.to_string(),
                "must be a positive pumping rate in g/s",
            ));
        }
        Ok(())
    }

    /// Checks `[bounds]` and the physical search's grid counts.
    fn validate_bounds(&self, file: &str) -> Result<(), DesignError> {
        let bad = |field: &str, value: f64, reason: &str| DesignError::Invalid {
            file: file.into(),
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        };
        let (b, s) = (&self.bounds, &self.search);
        if !(b.command_range_kg > 0.0) {
            return Err(bad("bounds.command_range_kg", b.command_range_kg, "must be a positive mass in kg"));
        }
        if !(b.min_rate_g_per_s > 0.0) {
            return Err(bad("bounds.min_rate_g_per_s", b.min_rate_g_per_s, "must be a positive pumping rate in g/s"));
        }
        if !(b.max_rate_g_per_s >= b.min_rate_g_per_s) {
            return Err(bad(
                "bounds.max_rate_g_per_s",
                b.max_rate_g_per_s,
                &format!("must be at least bounds.min_rate_g_per_s = {}", b.min_rate_g_per_s),
            ));
        }
        if !(b.min_stage_s > 0.0) {
            return Err(bad("bounds.min_stage_s", b.min_stage_s, "must be a positive time in s"));
        }
        if !(b.max_stage_s >= b.min_stage_s) {
            return Err(bad(
                "bounds.max_stage_s",
                b.max_stage_s,
                &format!("must be at least bounds.min_stage_s = {}", b.min_stage_s),
            ));
        }
        for (field, n) in [
            ("search.grid_commands", s.grid_commands),
            ("search.grid_rates", s.grid_rates),
            ("search.grid_stage_times", s.grid_stage_times),
        ] {
            if !(1..=MAX_GRID_POINTS).contains(&n) {
                return Err(bad(field, n as f64, &format!("must be 1 to {MAX_GRID_POINTS}")));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_file_is_the_report_grid() {
        let c = DesignConfig::from_toml_str("", "d.toml").unwrap();
        assert_eq!(c, DesignConfig { source: "d.toml".into(), ..DesignConfig::default() });
        assert_eq!((c.source_name(), DesignConfig::default().source_name()), ("d.toml", "<config>"));
        assert_eq!(c.grid.rates_g_per_s.len() * c.grid.amplitudes_kg.len() * c.grid.durations_s.len() * 4, 240);
    }

    #[test]
    fn bad_values_are_named() {
        let e = DesignConfig::from_toml_str("[grid]\nstages = 0\n", "d.toml").unwrap_err().to_string();
        assert!(e.contains("d.toml") && e.contains("grid.stages"), "{e}");
        let e = DesignConfig::from_toml_str("[grid]\nstagse = 3\n", "d.toml").unwrap_err().to_string();
        assert!(e.contains("stagse"), "{e}");
        let e = DesignConfig::from_toml_str("[constraints]\nmin_depth_m = 20.0\nmax_depth_m = 10.0\n", "d.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("min_depth_m"), "{e}");
        let e = DesignConfig::from_toml_str("[search]\ncriterion = \"b_optimal\"\n", "d.toml").unwrap_err().to_string();
        assert!(e.contains("search.criterion"), "{e}");
    }

    fn error(text: &str) -> String {
        DesignConfig::from_toml_str(text, "d.toml").unwrap_err().to_string()
    }

    /// A duration limit below the shortest schedule of the grid is refused up front with the
    /// file, the key, the value and the minimum; the minimum itself is allowed.
    #[test]
    fn max_duration_below_the_shortest_schedule_is_refused() {
        let e = error("[constraints]\nmax_duration_s = 100.0\n");
        assert!(
            e.contains("d.toml: constraints.max_duration_s = 100")
                && e.contains("grid.stages x bounds.min_stage_s = 4 x 40 s = 160 s")
                && e.contains("must be at least 160 s"),
            "{e}"
        );
        DesignConfig::from_toml_str("[constraints]\nmax_duration_s = 160.0\n", "d.toml").unwrap();
        let e = error(
            "[grid]\nstages = 2\ndurations_s = [45.0, 30.0]\n[search]\nspace = \"report-grid\"\n[constraints]\nmax_duration_s = 59.0\n",
        );
        assert!(e.contains("grid.stages x min(grid.durations_s) = 2 x 30 s = 60 s"), "{e}");
        let e = error("[grid]\nstages = 2\n[bounds]\nmin_stage_s = 30.0\n[constraints]\nmax_duration_s = 59.0\n");
        assert!(e.contains("grid.stages x bounds.min_stage_s = 2 x 30 s = 60 s"), "{e}");
    }

    /// The conventional section names the bad key, not a dump of the section.
    #[test]
    fn conventional_keys_are_named() {
        let e = error("[conventional]\nhalf_periods = 0\n");
        assert!(e.starts_with("d.toml: conventional.half_periods = 0: must be 1 to 1000"), "{e}");
        assert!(!e.contains("ConventionalConfig"), "{e}");
        let e = error("[conventional]\nrate_g_per_s = -6.0\n");
        assert!(e.starts_with("d.toml: conventional.rate_g_per_s = -6: must be a positive"), "{e}");
    }

    /// The experiment's glide and sampling are checked with the key, the value and the range.
    #[test]
    fn experiment_keys_are_named() {
        for (text, start) in [
            ("glide_angle_deg = 0.0", "d.toml: experiment.glide_angle_deg = 0: must be in (-90, 0) or (0, 90) deg"),
            ("glide_angle_deg = -95.0", "d.toml: experiment.glide_angle_deg = -95: must be in (-90, 0) or (0, 90)"),
            ("speed = 0.0", "d.toml: experiment.speed = 0: must be a positive speed"),
            ("sample_interval_s = 200.0", "d.toml: experiment.sample_interval_s = 200: must be at most the shortest"),
            ("sample_interval_s = 1e-6", "d.toml: experiment.sample_interval_s = 0.000001: the longest possible"),
        ] {
            let e = error(&format!("[experiment]\n{text}\n"));
            assert!(e.starts_with(start), "{e}");
        }
        let e = error("[constraints]\nmonitor_interval_s = 1e-6\n");
        assert!(e.starts_with("d.toml: constraints.monitor_interval_s = 0.000001: the longest possible"), "{e}");
        assert!(e.contains("(240 s)") && e.contains("10000000"), "{e}");
    }

    /// Every count that sizes an allocation or a thread pool is checked against its stated
    /// limit before anything is allocated or started, at 1e9 and at the largest TOML integer.
    #[test]
    fn counts_are_bounded_before_allocating() {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        for (text, start) in [
            ("[search]\nthreads = 100000", "d.toml: search.threads = 100000: must be at most"),
            (
                "[search]\nthreads = 9223372036854775807",
                "d.toml: search.threads = 9223372036854775807: must be at most",
            ),
            ("[search]\nbeam_width = 1000000000", "d.toml: search.beam_width = 1000000000: must be 1 to 1000"),
            (
                "[search]\nbeam_width = 9223372036854775807",
                "d.toml: search.beam_width = 9223372036854775807: must be 1",
            ),
            (
                "[search]\nrefine_iterations = 1000000000",
                "d.toml: search.refine_iterations = 1000000000: must be at most 1000",
            ),
            (
                "[conventional]\nhalf_periods = 1000000000",
                "d.toml: conventional.half_periods = 1000000000: must be 1 to 1000",
            ),
            (
                "[conventional]\nhalf_periods = 9223372036854775807",
                "d.toml: conventional.half_periods = 9223372036854775807: must be 1 to 1000",
            ),
        ] {
            let e = error(text);
            assert!(e.starts_with(start), "{text}: {e}");
        }
        assert!(error("[search]\nthreads = 100000").contains(&format!("{} available cores", cores)));
        let e = error("[grid]\nstages = 12\n[search]\nspace = \"report-grid\"\nbeam_width = 1000");
        assert!(e.contains("up to 2.64024e6 candidates") && e.contains("more than the limit of 1e6"), "{e}");
        // The physical grid: 5 x 5 commands x 2 rates x 3 stage times = 150 decisions per stage.
        let e = error("[grid]\nstages = 12\n[search]\nbeam_width = 1000");
        assert!(e.contains("up to 1.65015e6 candidates (150 decisions per stage"), "{e}");
        let e = error(&format!("[grid]\nrates_g_per_s = [{}]", vec!["3.0"; 101].join(", ")));
        assert!(e.starts_with("d.toml: grid.rates_g_per_s = a list of 101 numbers: must have at most 100"), "{e}");
        // The limits themselves are allowed.
        let ok = format!(
            "[search]\nthreads = {}\nrefine_iterations = 1000\n[conventional]\nhalf_periods = 1000\n",
            4 * cores
        );
        DesignConfig::from_toml_str(&ok, "d.toml").unwrap();
    }

    /// Non-finite numbers name their key; tolerances below the rounding of a double say so
    /// (not "no feasible design"); noise beyond the range of the information is refused.
    #[test]
    fn non_finite_and_extreme_values_name_the_key() {
        for (text, start) in [
            ("[constraints]\nmin_depth_m = nan", "d.toml: constraints.min_depth_m = NaN: must be a finite number"),
            (
                "[constraints]\nmonitor_interval_s = inf",
                "d.toml: constraints.monitor_interval_s = inf: must be a finite",
            ),
            ("[constraints]\nmax_depth_m = -inf", "d.toml: constraints.max_depth_m = -inf: must be a finite"),
            ("[conventional]\nrate_g_per_s = nan", "d.toml: conventional.rate_g_per_s = NaN: must be a finite"),
            ("[search]\nsearch_rtol = 1e-300", "d.toml: search.search_rtol = 1e-300: must be in [1e-13, 1e-2)"),
            ("[search]\nfinal_rtol = 1e-14", "d.toml: search.final_rtol = 1e-14: must be in [1e-13, 1e-2)"),
            (
                "[experiment]\nnoise = [1e154, 1e154, 1e154]",
                "d.toml: experiment.noise = [1e154, 1e154, 1e154]: omega2 = 1e154: standard deviations must be in [1e-30, 1e30]",
            ),
        ] {
            let e = error(text);
            assert!(e.starts_with(start), "{text}: {e}");
        }
    }
}
