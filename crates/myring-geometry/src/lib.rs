//! Myring hull geometry for torpedo-shaped underwater gliders (the CFD paper's "Hulke" and
//! friends): the profile, its hydrostatics, added masses, the ITTC numbers used to size a CFD
//! mesh, STL and SVG export, and CFD coefficient tables as a hydrodynamic model.
//!
//! * [`profile`]: [`Myring`], the validated profile r(x) (nose, cylinder, cubic tail).
//! * [`quadrature`]: adaptive Gauss-Kronrod (G7/K15) quadrature.
//! * [`hydrostatics`]: volume, wetted area, centre of buoyancy.
//! * [`added_mass`]: Lamb's prolate spheroid and strip theory.
//! * [`ittc`]: Reynolds number, ITTC-57 friction, boundary-layer thickness, first-cell height.
//! * [`stl`]: closed, outward-oriented triangulation; binary and ASCII STL; watertightness.
//! * [`svg`]: a plot of the profile as SVG text.
//! * [`cfd`]: CFD tables of `cl, cd, cm` against alpha: an interpolating
//!   [`glider_model::HydrodynamicModel`] and a least-squares fit of the quadratic K's.
//! * [`report`]: [`HullReport`], the JSON of `glider hull`.
//!
//! ```
//! use myring_geometry::{FlowConditions, HullReport, Myring, stl, svg};
//!
//! // The CFD paper's "Hulke" in Baltic water at 0.5 m/s, y+ = 2.4.
//! let hull = Myring::new(0.042, 0.688, 0.1, 0.085, 3.0, 25f64.to_radians())?;
//! let flow = FlowConditions::new(0.5, 1005.0, 1.33e-3, 2.4)?;
//! let report = HullReport::new(&hull, Some(&flow))?;
//! assert!((report.length - 0.83).abs() < 1e-12);
//! assert!((report.reynolds.unwrap() - 3.1e5).abs() < 0.1e5);
//!
//! let mut bytes = Vec::new();
//! stl::write_binary(&hull, 200, 64, &mut bytes)?;
//! assert_eq!(bytes.len(), 84 + 50 * 2 * 64 * (200 - 2));
//! assert!(svg::profile_svg(&hull).contains("x [m]"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

pub mod added_mass;
pub mod cfd;
mod error;
pub mod hydrostatics;
pub mod ittc;
pub mod profile;
pub mod quadrature;
pub mod report;
pub mod stl;
pub mod svg;

pub use added_mass::{AddedMass, AddedMassMethod, EquivalentSpheroid, LambCoefficients};
pub use cfd::{CfdError, CfdTable, QuadraticFit, ReferenceConditions, TabulatedHydro};
pub use error::HullError;
pub use hydrostatics::Hydrostatics;
pub use ittc::{FlowConditions, IttcNumbers};
pub use profile::{Myring, Section};
pub use quadrature::Quadrature;
pub use report::HullReport;
pub use stl::{Mesh, StlError};
