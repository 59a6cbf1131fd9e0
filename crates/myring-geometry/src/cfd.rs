//! CFD coefficient tables (`alpha_deg,cl,cd,cm`, e.g. the paper's -8..8 deg sweep at 0.5 m/s)
//! as a hydrodynamic model and as data for the report's quadratic K's.
//!
//! With `q = 1/2 rho S V^2` (reference area S, reference length l):
//!
//! ```text
//! L = q CL(alpha),   D = q CD(alpha),   M = q l CM(alpha)
//! ```
//!
//! * [`TabulatedHydro`] interpolates the coefficients linearly in alpha, in the model's scalar
//!   type, so dual numbers carry exact derivatives of the interpolant. Outside the table it
//!   **extrapolates linearly** with the first or last interval (it does not clamp). The table
//!   has no pitch-rate damping: `omega2` is ignored.
//! * [`fit_quadratic`] fits report eq. 9, `L = (K_L0 + K_L alpha) V^2`,
//!   `D = (K_D0 + K_D alpha^2) V^2`, `M = (K_M0 + K_M alpha) V^2`, by linear least squares on
//!   the forces at the reference speed (so each `K = 1/2 rho S C`, times `l` for the moment).
//!
//! The coefficients are taken to be Reynolds-independent (forces scale with V^2 at any speed),
//! the moment to be about the centre of buoyancy, and the signs those of
//! [`glider_model::HydroForces`] (lift perpendicular to the velocity, drag opposite it, moment
//! nose-up positive). Converting a CFD export to these conventions is the user's job.
use crate::error::positive;
use glider_model::{HydroForces, HydrodynamicModel, QuadraticHydro, Scalar};
use lsq_solver::{LeastSquares, LsqError};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use thiserror::Error;

/// The header a CFD table must have.
pub const HEADER: [&str; 4] = ["alpha_deg", "cl", "cd", "cm"];

/// Errors reading a CFD table or fitting it.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CfdError {
    /// The first (non-comment) line is not the header.
    #[error("{source_name}:{line}: header must be `alpha_deg,cl,cd,cm`, found `{found}`")]
    Header {
        /// File name (for messages).
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// The line found.
        found: String,
    },
    /// A row with the wrong number of fields.
    #[error("{source_name}:{line}: expected 4 fields (alpha_deg,cl,cd,cm), found {found}")]
    FieldCount {
        /// File name.
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// Fields found.
        found: usize,
    },
    /// A field that is not a finite number.
    #[error("{source_name}:{line}: field {field} = `{text}` is not a finite number")]
    Field {
        /// File name.
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// Column name.
        field: &'static str,
        /// The text found.
        text: String,
    },
    /// alpha does not increase strictly.
    #[error(
        "{source_name}:{line}: field alpha_deg = {alpha_deg} must be greater than the previous row's {previous_deg} (strictly increasing)"
    )]
    NotIncreasing {
        /// File name.
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// The value on this line (deg).
        alpha_deg: f64,
        /// The previous value (deg).
        previous_deg: f64,
    },
    /// Fewer than 3 data rows.
    #[error("{source_name}: {rows} data row(s); a CFD table needs at least 3")]
    TooFewRows {
        /// File name.
        source_name: String,
        /// Rows found.
        rows: usize,
    },
    /// A reference condition out of range.
    #[error("reference {field} = {value}: must be finite and > 0")]
    Reference {
        /// `area`, `length`, `speed` or `density`.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// The file could not be read.
    #[error("{source_name}: {message}")]
    Io {
        /// File name.
        source_name: String,
        /// Operating-system message.
        message: String,
    },
    /// The least-squares solver refused the fit.
    #[error("fit of the {force} coefficients: {error}")]
    Fit {
        /// `lift`, `drag` or `moment`.
        force: &'static str,
        /// The solver's error.
        error: LsqError,
    },
}

/// A CFD table: coefficients against strictly increasing angle of attack.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CfdTable {
    /// Angle of attack (deg).
    pub alpha_deg: Vec<f64>,
    /// Lift coefficient CL [-].
    pub cl: Vec<f64>,
    /// Drag coefficient CD [-].
    pub cd: Vec<f64>,
    /// Pitching-moment coefficient CM [-] (about the CB).
    pub cm: Vec<f64>,
}

impl CfdTable {
    /// Parses CSV text with header `alpha_deg,cl,cd,cm` (fields trimmed; blank lines and lines
    /// starting with `#` are skipped). `source` names the file in errors.
    pub fn from_csv_str(text: &str, source: &str) -> Result<Self, CfdError> {
        let src = || source.to_string();
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((hline, header)) = lines.next() else {
            return Err(CfdError::TooFewRows { source_name: src(), rows: 0 });
        };
        if header.split(',').map(str::trim).ne(HEADER) {
            return Err(CfdError::Header { source_name: src(), line: hline, found: header.to_string() });
        }
        let mut t = Self { alpha_deg: vec![], cl: vec![], cd: vec![], cm: vec![] };
        for (line, row) in lines {
            let fields: Vec<&str> = row.split(',').map(str::trim).collect();
            if fields.len() != 4 {
                return Err(CfdError::FieldCount { source_name: src(), line, found: fields.len() });
            }
            let mut v = [0.0; 4];
            for (k, (text, field)) in fields.iter().zip(HEADER).enumerate() {
                v[k] = text.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| CfdError::Field {
                    source_name: src(),
                    line,
                    field,
                    text: text.to_string(),
                })?;
            }
            if let Some(&previous_deg) = t.alpha_deg.last()
                && v[0] <= previous_deg
            {
                return Err(CfdError::NotIncreasing { source_name: src(), line, alpha_deg: v[0], previous_deg });
            }
            t.alpha_deg.push(v[0]);
            t.cl.push(v[1]);
            t.cd.push(v[2]);
            t.cm.push(v[3]);
        }
        if t.alpha_deg.len() < 3 {
            return Err(CfdError::TooFewRows { source_name: src(), rows: t.alpha_deg.len() });
        }
        Ok(t)
    }

    /// Reads a table from a file.
    pub fn from_path(path: &std::path::Path) -> Result<Self, CfdError> {
        let source = path.display().to_string();
        let text = glider_model::ballast_actuator::read_text(path)
            .map_err(|e| CfdError::Io { source_name: source.clone(), message: e.to_string() })?;
        Self::from_csv_str(&text, &source)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.alpha_deg.len()
    }

    /// Whether the table is empty (never, for a parsed table).
    pub fn is_empty(&self) -> bool {
        self.alpha_deg.is_empty()
    }
}

/// The conditions the coefficients are referred to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReferenceConditions {
    /// Reference area S [m^2].
    pub area: f64,
    /// Reference length l of the moment coefficient (m).
    pub length: f64,
    /// Speed of the CFD runs V [m/s] (the fit's residuals are forces at this speed).
    pub speed: f64,
    /// Fluid density rho [kg/m^3].
    pub density: f64,
}

impl ReferenceConditions {
    /// Validated reference conditions (all finite and > 0).
    pub fn new(area: f64, length: f64, speed: f64, density: f64) -> Result<Self, CfdError> {
        let r = Self { area, length, speed, density };
        r.validate()?;
        Ok(r)
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), CfdError> {
        for (field, value) in
            [("area", self.area), ("length", self.length), ("speed", self.speed), ("density", self.density)]
        {
            positive(field, value).map_err(|_| CfdError::Reference { field, value })?;
        }
        Ok(())
    }

    /// 1/2 rho S [kg/m].
    pub fn half_rho_s(&self) -> f64 {
        0.5 * self.density * self.area
    }
}

/// A [`HydrodynamicModel`] interpolating a CFD table linearly in alpha (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TabulatedHydro {
    alpha: Vec<f64>,
    table: CfdTable,
    reference: ReferenceConditions,
}

impl TabulatedHydro {
    /// The model of `table` referred to `reference`.
    pub fn new(table: CfdTable, reference: ReferenceConditions) -> Result<Self, CfdError> {
        reference.validate()?;
        let alpha = table.alpha_deg.iter().map(|a| a.to_radians()).collect();
        Ok(Self { alpha, table, reference })
    }

    /// The table.
    pub fn table(&self) -> &CfdTable {
        &self.table
    }

    /// The reference conditions.
    pub fn reference(&self) -> &ReferenceConditions {
        &self.reference
    }

    /// Index `i` of the interval `[alpha_i, alpha_i+1]` used at `alpha` (rad): the one holding
    /// it, or the first / last one outside the table.
    pub fn interval(&self, alpha: f64) -> usize {
        self.alpha.partition_point(|&a| a <= alpha).saturating_sub(1).min(self.alpha.len() - 2)
    }
}

impl<T: Scalar> HydrodynamicModel<T> for TabulatedHydro {
    fn forces(&self, alpha: T, speed_sq: T, _omega2: T) -> HydroForces<T> {
        let i = self.interval(alpha.value());
        let (a0, a1) = (self.alpha[i], self.alpha[i + 1]);
        let w = (alpha - a0) * (1.0 / (a1 - a0));
        let lerp = |y: &[f64]| w * (y[i + 1] - y[i]) + y[i];
        let q = speed_sq * self.reference.half_rho_s();
        HydroForces {
            lift: q * lerp(&self.table.cl),
            drag: q * lerp(&self.table.cd),
            moment: q * lerp(&self.table.cm) * self.reference.length,
        }
    }
}

/// RMS residuals of a fit, as forces at the reference speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FitResiduals {
    /// Lift (N).
    pub lift: f64,
    /// Drag (N).
    pub drag: f64,
    /// Moment [N m].
    pub moment: f64,
}

/// The report's quadratic model fitted to a CFD table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct QuadraticFit {
    /// The fitted K's (`k_omega2 = 0`).
    pub hydro: QuadraticHydro,
    /// RMS residuals per force.
    pub rms: FitResiduals,
    /// The reference conditions of the table.
    pub reference: ReferenceConditions,
}

impl QuadraticFit {
    /// The fit as a `[hydrodynamics]` section of the vehicle file.
    pub fn toml_section(&self) -> String {
        let h = &self.hydro;
        let r = &self.reference;
        format!(
            "[hydrodynamics]             # least-squares fit to a CFD table (S = {} m^2, l = {} m, V = {} m/s, rho = {} kg/m^3)\n\
             k_l0 = {:?}\nk_l = {:?}\nk_d0 = {:?}\nk_d = {:?}\nk_m0 = {:?}\nk_m = {:?}\n",
            r.area, r.length, r.speed, r.density, h.k_l0, h.k_l, h.k_d0, h.k_d, h.k_m0, h.k_m
        )
    }
}

/// Fits `K_L0, K_L`, `K_D0, K_D` and `K_M0, K_M` to the forces of `table` at the reference
/// speed by three linear least-squares problems solved by `solver` (module docs).
///
/// ```
/// use myring_geometry::cfd::{CfdTable, ReferenceConditions, fit_quadratic};
/// let csv = "alpha_deg,cl,cd,cm\n-4,-0.4,0.05,0.02\n0,0.0,0.04,0.0\n4,0.4,0.05,-0.02\n8,0.8,0.08,-0.04\n";
/// let table = CfdTable::from_csv_str(csv, "sweep.csv")?;
/// let reference = ReferenceConditions::new(0.0057, 0.83, 0.5, 1005.0)?;
/// let fit = fit_quadratic(&table, &reference, &lsq_solver::NalgebraSvd::new())?;
/// assert!(fit.hydro.k_l > 0.0 && fit.rms.lift < 1e-12);
/// assert!(fit.toml_section().starts_with("[hydrodynamics]"));
/// # Ok::<(), myring_geometry::CfdError>(())
/// ```
pub fn fit_quadratic<S: LeastSquares>(
    table: &CfdTable,
    reference: &ReferenceConditions,
    solver: &S,
) -> Result<QuadraticFit, CfdError> {
    reference.validate()?;
    let v2 = reference.speed * reference.speed;
    let q = reference.half_rho_s() * v2;
    let alpha: Vec<f64> = table.alpha_deg.iter().map(|a| a.to_radians()).collect();
    let m = alpha.len();
    let fit = |force: &'static str, names: [&str; 2], regressor: &dyn Fn(f64) -> f64, y: &[f64], scale: f64| {
        let a = DMatrix::from_fn(m, 2, |i, j| if j == 0 { v2 } else { v2 * regressor(alpha[i]) });
        let b = DVector::from_fn(m, |i, _| q * scale * y[i]);
        let s = solver.solve(&a, &b, &names).map_err(|error| CfdError::Fit { force, error })?;
        Ok::<_, CfdError>(([s.x[0], s.x[1]], s.residual.norm() / (m as f64).sqrt()))
    };
    let (l, rl) = fit("lift", ["k_l0", "k_l"], &|a| a, &table.cl, 1.0)?;
    let (d, rd) = fit("drag", ["k_d0", "k_d"], &|a| a * a, &table.cd, 1.0)?;
    let (mm, rm) = fit("moment", ["k_m0", "k_m"], &|a| a, &table.cm, reference.length)?;
    Ok(QuadraticFit {
        hydro: QuadraticHydro::from_six([l[0], l[1], d[0], d[1], mm[0], mm[1]]),
        rms: FitResiduals { lift: rl, drag: rd, moment: rm },
        reference: *reference,
    })
}
