//! Where the state at t = 0 of an identification comes from: the documented rule, applied
//! once for `glider identify` and the Python `identify` alike.
//!
//! * **Default kind**: known when every data file has a full t = 0 row (theta, omega2, v1, v3,
//!   fore_fill, aft_fill, as `glider simulate` writes); otherwise trim.
//! * **Known**: the full t = 0 row; else the row's values and the options (pitch, fills), with
//!   the steady glide of the options' angle and speed, computed with the vehicle file's
//!   coefficients, for what they leave out (a warning says so: held fixed, it biases the
//!   estimates when those coefficients are a guess).
//! * **Trim**: the steady glide of the known fills (t = 0 row or option) for the current
//!   coefficients ([`InitialCondition::TrimAtFills`]); without known fills, the steady glide of
//!   the options' angle and speed, whose fills follow the coefficients too
//!   ([`InitialCondition::TrimAtGlide`]).
//! * **Estimate**: Omega2, v1, v3, theta at t = 0 are unknowns started from the trim of the
//!   known fills and what the row and the options give.
//!
//! The depth at t = 0 is the option's, else the row's; without either and with depth an
//! output, its offset is estimated, started from the first depth sample.
use crate::{IdentError, ObservedData};
use ballast_actuator::TwinEngines;
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::trim::{trim_at_fills, trim_at_glide};
use glider_model::{GlideSpec, Output, QuadraticHydro, TwinEngineGlider};
use nalgebra::SVector;
use sensitivity::{InitialCondition, InitialState};

/// The glider whose coefficients are the guess.
type Glider = TwinEngineGlider<f64, QuadraticHydro>;

/// What the options say about the state at t = 0 (`glider identify --initial-state,
/// --initial-theta-deg, --initial-fills, --initial-depth, --glide-angle-deg, --speed`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialRequest {
    /// The kind of start; `None`: the default rule.
    pub state: Option<InitialState>,
    /// The pitch at t = 0 (deg), when no t = 0 row gives it.
    pub theta_deg: Option<f64>,
    /// The fore and aft fills at t = 0 (kg), when no t = 0 row gives them.
    pub fills: Option<(f64, f64)>,
    /// The depth at t = 0 (m), when it is known.
    pub depth: Option<f64>,
    /// The glide-path angle (deg) of the steady glide a start is known by.
    pub glide_angle_deg: f64,
    /// The speed (m/s) of that glide.
    pub speed: f64,
}

impl Default for InitialRequest {
    /// The default rule, the glide of -30 deg at 0.4 m/s.
    fn default() -> Self {
        Self { state: None, theta_deg: None, fills: None, depth: None, glide_angle_deg: -30.0, speed: 0.4 }
    }
}

/// Where a start came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartSource {
    /// The data's full t = 0 row.
    DataRow,
    /// The t = 0 row and the options, nothing left out.
    DataRowAndFlags,
    /// The options, the steady glide for what they leave out (equation error's words).
    FlagsAndGlide,
    /// Part or all of it the steady glide of the options' angle and speed with the vehicle
    /// file's coefficients, held fixed.
    KnownGlide,
    /// The steady glide (or its start) of the t = 0 row's fills.
    FillsOfDataRow,
    /// The steady glide (or its start) of the option's fills.
    FillsOfFlags,
    /// The steady glide of the options' angle and speed for the current coefficients.
    GlideForCurrent,
}

impl StartSource {
    /// In words, as the reports give it.
    pub fn describe(self) -> &'static str {
        match self {
            Self::DataRow => "data row at t = 0",
            Self::DataRowAndFlags => "data row at t = 0 and flags",
            Self::FlagsAndGlide => "flags (steady glide for what they leave out)",
            Self::KnownGlide => "steady glide of --glide-angle-deg/--speed with the vehicle file's coefficients",
            Self::FillsOfDataRow => "fills of the data row at t = 0",
            Self::FillsOfFlags => "fills of --initial-fills",
            Self::GlideForCurrent => "steady glide of --glide-angle-deg/--speed for the current coefficients",
        }
    }
}

/// A resolved start: its condition, the state and fills it starts from at the guessed
/// coefficients, and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// How the state at t = 0 is defined.
    pub condition: InitialCondition,
    /// The state `x, z, theta, Omega2, v1, v3` at t = 0 at the guess (for a trim start, the
    /// starting point; z is the depth or its starting value).
    pub y0: SVector<f64, 6>,
    /// The fills at t = 0 at the guess (kg).
    pub fills: (f64, f64),
    /// Where it came from.
    pub source: StartSource,
    /// A warning for the user, if the start is held fixed at a guess.
    pub warning: Option<String>,
}

/// A known start: the state and fills at t = 0, what of them came from the steady glide of the
/// vehicle file's coefficients (empty: nothing), and whether the data row gave it all.
#[derive(Debug, Clone, PartialEq)]
pub struct KnownStart {
    /// The state `x, z, theta, Omega2, v1, v3` (z = 0: the depth is set apart).
    pub y0: SVector<f64, 6>,
    /// The fills (kg).
    pub fills: (f64, f64),
    /// What came from the glide: `theta`, `omega2`, `v1`, `v3`, `fills`.
    pub from_glide: Vec<&'static str>,
    /// Whether the t = 0 row gave the whole state.
    pub full_row: bool,
}

impl InitialRequest {
    /// The kind of start of experiments with these data: the option's, else known when every
    /// file has a full t = 0 row, else trim.
    pub fn state_for(&self, data: &[ObservedData]) -> InitialState {
        match self.state {
            Some(s) => s,
            None if data.iter().all(|d| d.initial.is_some_and(|i| i.full_state().is_some())) => InitialState::Known,
            None => InitialState::Trim,
        }
    }

    /// Checks the options' values: the fills within the engines' range, the depth finite.
    pub fn check(&self, engines: &TwinEngines) -> Result<(), IdentError> {
        if let Some((f, a)) = self.fills {
            for (engine, v) in [("fore", f), ("aft", a)] {
                engines.check_fill(engine, v).map_err(|e| IdentError::within("--initial-fills", e.into()))?;
            }
        }
        if let Some(d) = self.depth.filter(|d| !d.is_finite()) {
            return Err(IdentError::Request(format!("--initial-depth {d}: must be a finite depth in m")));
        }
        Ok(())
    }

    /// The steady glide of the options' angle and speed with `glider`'s coefficients, and the
    /// fills that hold it.
    fn known_glide(&self, glider: &Glider) -> Result<(glider_model::steady::SteadyGlide, (f64, f64)), IdentError> {
        let context = "initial steady glide";
        let g = steady_glide(
            &glider.vehicle,
            &glider.hydro,
            self.glide_angle_deg.to_radians(),
            GlideSpec::Speed(self.speed),
        )
        .map_err(|e| IdentError::within(context, e.into()))?;
        let fills =
            twin_fills(&glider.vehicle, &glider.engines, &g).map_err(|e| IdentError::within(context, e.into()))?;
        Ok((g, fills))
    }

    /// A known start from the row and the options, the steady glide of the vehicle file's
    /// coefficients for what they leave out.
    pub fn known(&self, glider: &Glider, data: &ObservedData) -> Result<KnownStart, IdentError> {
        self.known_with(glider, data, self.fills_of(data)?)
    }

    /// [`InitialRequest::known`] with the fills already taken from the row or the options.
    fn known_with(
        &self,
        glider: &Glider,
        data: &ObservedData,
        fills: Option<(f64, f64)>,
    ) -> Result<KnownStart, IdentError> {
        let row = data.initial;
        if let Some(y) = row.and_then(|r| r.full_state()) {
            let fills = fills.expect("a full row has the fills");
            return Ok(KnownStart { y0: y, fills, from_glide: Vec::new(), full_row: true });
        }
        let given = [
            (2, "theta", row.and_then(|r| r.theta).or(self.theta_deg.map(f64::to_radians))),
            (3, "omega2", row.and_then(|r| r.omega2)),
            (4, "v1", row.and_then(|r| r.v1)),
            (5, "v3", row.and_then(|r| r.v3)),
        ];
        let mut missing: Vec<&'static str> = given.iter().filter(|g| g.2.is_none()).map(|g| g.1).collect();
        if fills.is_none() {
            missing.push("fills");
        }
        let glide = if missing.is_empty() { None } else { Some(self.known_glide(glider)?) };
        let mut y = glide.as_ref().map_or_else(SVector::zeros, |g| g.0.twin_state());
        for (i, _, v) in given {
            if let Some(v) = v {
                y[i] = v;
            }
        }
        let fills = fills.or(glide.map(|g| g.1)).expect("the glide gives the fills");
        Ok(KnownStart { y0: y, fills, from_glide: missing, full_row: false })
    }

    /// The fills at t = 0 of `data`: its t = 0 row's or the option's (not both).
    fn fills_of(&self, data: &ObservedData) -> Result<Option<(f64, f64)>, IdentError> {
        let row = data.initial;
        let shown = &data.source;
        let row_fills = row.and_then(|r| r.fills);
        if row_fills.is_some() && self.fills.is_some() {
            return Err(IdentError::Request(format!(
                "--initial-fills: {shown} has a t = 0 row with the fills, which give the initial fills"
            )));
        }
        if row.and_then(|r| r.theta).is_some() && self.theta_deg.is_some() {
            return Err(IdentError::Request(format!(
                "--initial-theta-deg: {shown} has a t = 0 row with theta, which gives the initial pitch"
            )));
        }
        Ok(row_fills.or(self.fills))
    }

    /// The start of one experiment of output error, of kind `state`, for the data `data` and
    /// the guessed coefficients of `glider` (see the module's rule).
    pub fn resolve(&self, state: InitialState, glider: &Glider, data: &ObservedData) -> Result<Start, IdentError> {
        let shown = &data.source;
        let row = data.initial;
        let fills = self.fills_of(data)?;
        let (mut y0, fills0, source, condition, warning) = match (state, fills) {
            (InitialState::Known, _) => {
                let KnownStart { y0: y, fills: f, from_glide: missing, full_row } =
                    self.known_with(glider, data, fills)?;
                let (source, warning) = match (full_row, missing.is_empty()) {
                    (true, _) => (StartSource::DataRow, None),
                    (false, true) => (StartSource::DataRowAndFlags, None),
                    (false, false) => (
                        StartSource::KnownGlide,
                        Some(format!(
                            "--initial-state known: {} at t = 0 of {shown} come from the steady glide of \
                             --glide-angle-deg {} --speed {} computed with the vehicle file's coefficients and held \
                             fixed; if those coefficients are a guess the estimates are biased: use --initial-state \
                             trim (known fills) or estimate",
                            missing.join(", "),
                            self.glide_angle_deg,
                            self.speed
                        )),
                    ),
                };
                (y, f, source, InitialCondition::Known { y0: y, fills: f }, warning)
            }
            (_, Some(f)) => {
                // The starting point: the steady glide of the fills for the guessed
                // coefficients, with what the t = 0 row or the options say.
                let mut y = trim_at_fills(glider, f, &[])
                    .map_err(|e| IdentError::within(&format!("initial state of {shown}"), e.into()))?
                    .state;
                if let Some(r) = row {
                    for (i, v) in [(2, r.theta), (3, r.omega2), (4, r.v1), (5, r.v3)] {
                        y[i] = v.unwrap_or(y[i]);
                    }
                }
                if let Some(t) = self.theta_deg {
                    y[2] = t.to_radians();
                }
                let source = if row.and_then(|r| r.fills).is_some() {
                    StartSource::FillsOfDataRow
                } else {
                    StartSource::FillsOfFlags
                };
                let condition = match state {
                    InitialState::Estimate => InitialCondition::Estimate { y0: y, fills: f },
                    _ => InitialCondition::TrimAtFills { fills: f },
                };
                (y, f, source, condition, None)
            }
            (InitialState::Trim, None) => {
                // Known by its glide: the fills and the attitude follow the coefficients; the
                // guess's glide is only the starting point.
                let xi = self.glide_angle_deg.to_radians();
                let t = trim_at_glide(glider, xi, self.speed, &[]).map_err(|e| {
                    IdentError::within(&format!("initial state of {shown}: --glide-angle-deg/--speed"), e.into())
                })?;
                if let Some(th) = row.and_then(|r| r.theta).or(self.theta_deg.map(f64::to_radians)) {
                    return Err(IdentError::Request(format!(
                        "--initial-state trim: {shown} gives theta = {th} rad at t = 0 but no fills: a trim start known \
                         by --glide-angle-deg/--speed has the pitch of that glide; give the fills (--initial-fills or a \
                         t = 0 row) or use --initial-state estimate"
                    )));
                }
                let mut y = t.state;
                y[1] = 0.0;
                let condition = InitialCondition::TrimAtGlide { xi, speed: self.speed };
                (y, t.fills, StartSource::GlideForCurrent, condition, None)
            }
            (_, None) => {
                return Err(IdentError::Request(format!(
                    "--initial-state estimate: the initial fills of {shown} are needed (--initial-fills F,A or \
                     fore_fill, aft_fill columns in a t = 0 row), or use --initial-state trim (the steady glide of \
                     --glide-angle-deg/--speed, its fills following the coefficients)"
                )));
            }
        };
        y0[1] = match (self.depth, row.and_then(|r| r.depth)) {
            (Some(d), _) | (None, Some(d)) => d,
            // Estimated: start from the first depth sample.
            _ if data.outputs.contains(Output::Depth) => {
                data.y[0][data.outputs.outputs().iter().position(|&o| o == Output::Depth).unwrap_or(0)]
            }
            _ => 0.0,
        };
        let condition = match condition {
            InitialCondition::Known { fills, .. } => InitialCondition::Known { y0, fills },
            InitialCondition::Estimate { fills, .. } => InitialCondition::Estimate { y0, fills },
            other => other,
        };
        Ok(Start { condition, y0, fills: fills0, source, warning })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glider_model::VehicleFile;

    fn guess() -> Glider {
        let f = VehicleFile::report();
        TwinEngineGlider { vehicle: f.vehicle, engines: f.require_engines().unwrap(), hydro: f.hydrodynamics }
    }

    fn data(text: &str) -> ObservedData {
        ObservedData::from_csv_str(text, "d.csv", &"theta,depth,speed".parse().unwrap()).unwrap()
    }

    const FULL: &str = "t,theta,omega2,v1,v3,fore_fill,aft_fill,depth,speed\n\
                        0,-0.5,0,0.4,0.01,0.76,0.31,2,0.4\n\
                        1,-0.5,0,0.4,0.01,0.76,0.31,3,0.4\n2,-0.5,0,0.4,0.01,0.76,0.31,3.5,0.4\n";
    const NO_ROW: &str = "t,theta,depth,speed\n1,-0.5,3,0.4\n2,-0.5,3.5,0.4\n";

    #[test]
    fn the_documented_rule_picks_the_start() {
        let g = guess();
        let req = InitialRequest::default();
        // A full t = 0 row: known, the row's state and depth.
        let full = data(FULL);
        assert_eq!(req.state_for(std::slice::from_ref(&full)), InitialState::Known);
        let s = req.resolve(InitialState::Known, &g, &full).unwrap();
        assert_eq!(s.source, StartSource::DataRow);
        assert_eq!(s.y0.as_slice(), &[0.0, 2.0, -0.5, 0.0, 0.4, 0.01]);
        assert_eq!(s.condition, InitialCondition::Known { y0: s.y0, fills: (0.76, 0.31) });
        // No row: trim; with fills from the options, the trim of those fills at the guess.
        let bare = data(NO_ROW);
        assert_eq!(req.state_for(std::slice::from_ref(&bare)), InitialState::Trim);
        let with_fills = InitialRequest { fills: Some((0.76, 0.31)), ..req };
        let s = with_fills.resolve(InitialState::Trim, &g, &bare).unwrap();
        let trim = trim_at_fills(&g, (0.76, 0.31), &[]).unwrap().state;
        assert_eq!(s.condition, InitialCondition::TrimAtFills { fills: (0.76, 0.31) });
        assert_eq!(s.source, StartSource::FillsOfFlags);
        assert_eq!(&s.y0.as_slice()[2..], &trim.as_slice()[2..]);
        // The depth offset is unknown: it starts from the first depth sample.
        assert_eq!(s.y0[1], 3.0);
        // Without fills: the trim of the glide, whose fills follow the coefficients.
        let s = req.resolve(InitialState::Trim, &g, &bare).unwrap();
        assert_eq!(s.condition, InitialCondition::TrimAtGlide { xi: (-30f64).to_radians(), speed: 0.4 });
        assert_eq!(s.fills, trim_at_glide(&g, (-30f64).to_radians(), 0.4, &[]).unwrap().fills);
        // Known without a row: the glide of the guess, held fixed, with a warning naming it all.
        let s = req.resolve(InitialState::Known, &g, &bare).unwrap();
        assert_eq!(s.source, StartSource::KnownGlide);
        assert!(s.warning.unwrap().contains("theta, omega2, v1, v3, fills at t = 0 of d.csv"));
    }

    #[test]
    fn contradictions_and_missing_fills_are_errors() {
        let g = guess();
        let full = data(FULL);
        let both = InitialRequest { fills: Some((0.7, 0.3)), ..InitialRequest::default() };
        let e = both.resolve(InitialState::Known, &g, &full).unwrap_err().to_string();
        assert!(e.contains("--initial-fills: d.csv has a t = 0 row with the fills"), "{e}");
        let theta = InitialRequest { theta_deg: Some(-20.0), ..InitialRequest::default() };
        let e = theta.resolve(InitialState::Known, &g, &full).unwrap_err().to_string();
        assert!(e.contains("--initial-theta-deg: d.csv has a t = 0 row with theta"), "{e}");
        let bare = data(NO_ROW);
        let e = InitialRequest::default().resolve(InitialState::Estimate, &g, &bare).unwrap_err().to_string();
        assert!(e.contains("the initial fills of d.csv are needed"), "{e}");
        let e = theta.resolve(InitialState::Trim, &g, &bare).unwrap_err().to_string();
        assert!(e.contains("gives theta = "), "{e}");
        let out = InitialRequest { fills: Some((5.0, 0.3)), ..InitialRequest::default() };
        let e = out.check(&g.engines).unwrap_err().to_string();
        assert!(e.starts_with("--initial-fills"), "{e}");
    }
}
