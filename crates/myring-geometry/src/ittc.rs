//! The flow numbers the CFD paper uses to size its mesh (paper eqs. 3-5):
//!
//! ```text
//! Re    = V L / nu,  nu = mu / rho
//! C_f   = 0.075 / (log10 Re - 2)^2                 (ITTC-1957 friction line)
//! delta = 0.035 L Re^(-1/7)                        (boundary-layer thickness, as printed)
//! y     = L y+ / (Re sqrt(C_f / 2))                (first-cell height for a target y+)
//! ```
//!
//! The boundary-layer formula is reproduced **as printed in the paper**; it has not been
//! verified against the ITTC guideline it cites. With the paper's numbers the formula gives
//! Re = 3.1e5 and C_f = 0.0061 (the paper prints Re = 3e5 and C_f = 0.0063).
use crate::HullError;
use crate::error::positive;
use serde::Serialize;

/// Free-stream conditions of a CFD run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlowConditions {
    /// Flow speed V [m/s].
    pub speed: f64,
    /// Fluid density rho [kg/m^3].
    pub density: f64,
    /// Dynamic viscosity mu [kg/(m s)].
    pub viscosity: f64,
    /// Target dimensionless wall distance y+ of the first cell [-].
    pub y_plus: f64,
}

impl FlowConditions {
    /// Validated conditions: every value finite and > 0.
    pub fn new(speed: f64, density: f64, viscosity: f64, y_plus: f64) -> Result<Self, HullError> {
        let f = Self { speed, density, viscosity, y_plus };
        f.validate()?;
        Ok(f)
    }

    /// The paper's Baltic-Sea run: V = 0.5 m/s, rho = 1005 kg/m^3, mu = 1.33e-3 kg/(m s), y+ = 2.4.
    pub fn paper() -> Self {
        Self { speed: 0.5, density: 1005.0, viscosity: 1.33e-3, y_plus: 2.4 }
    }

    /// Checks every field (finite, > 0); the error names it.
    pub fn validate(&self) -> Result<(), HullError> {
        positive("speed V", self.speed)?;
        positive("density rho", self.density)?;
        positive("viscosity mu", self.viscosity)?;
        positive("y_plus y+", self.y_plus)
    }

    /// Kinematic viscosity nu = mu / rho [m^2/s].
    pub fn kinematic_viscosity(&self) -> f64 {
        self.viscosity / self.density
    }
}

/// The ITTC numbers of a hull of length `length` in a flow.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IttcNumbers {
    /// Reynolds number V L / nu [-].
    pub reynolds: f64,
    /// ITTC-1957 friction coefficient [-].
    pub cf_ittc57: f64,
    /// Boundary-layer thickness 0.035 L Re^(-1/7) (m) (as printed in the paper).
    pub bl_thickness: f64,
    /// First-cell height L y+ / (Re sqrt(C_f/2)) (m).
    pub first_cell_height: f64,
}

impl IttcNumbers {
    /// The numbers for a body of length `length` (m). The ITTC-57 line needs `log10 Re > 2`
    /// (Re > 100); below that it is refused.
    pub fn new(length: f64, flow: &FlowConditions) -> Result<Self, HullError> {
        positive("length L", length)?;
        flow.validate()?;
        let reynolds = flow.speed * length / flow.kinematic_viscosity();
        crate::error::check(
            "reynolds Re",
            reynolds,
            reynolds > 100.0,
            "the ITTC-1957 line 0.075/(log10 Re - 2)^2 needs Re > 100",
        )?;
        let cf_ittc57 = 0.075 / (reynolds.log10() - 2.0).powi(2);
        Ok(Self {
            reynolds,
            cf_ittc57,
            bl_thickness: 0.035 * length * reynolds.powf(-1.0 / 7.0),
            first_cell_height: length * flow.y_plus / (reynolds * (0.5 * cf_ittc57).sqrt()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Myring;
    use approx::assert_relative_eq;

    #[test]
    fn hulke_in_the_baltic_matches_the_paper() {
        let h = Myring::hulke();
        let flow = FlowConditions::paper();
        let n = IttcNumbers::new(h.length(), &flow).unwrap();
        // Paper: "Re = 3e5". The formula gives 0.5 * 0.83 * 1005 / 1.33e-3 = 3.136e5.
        assert!((n.reynolds - 3.1e5).abs() <= 0.1e5, "{}", n.reynolds);
        assert_relative_eq!(n.reynolds, 0.5 * 0.83 * 1005.0 / 1.33e-3, max_relative = 1e-14);
        // Paper prints C_f = 0.0063; the formula at Re = 3.136e5 gives 0.00614 (at Re = 3e5: 0.00620).
        assert!((n.cf_ittc57 - 0.0061).abs() < 0.0001, "{}", n.cf_ittc57);
        assert_eq!(flow.y_plus, 2.4);
        // Independent evaluation of the first-cell and boundary-layer formulas.
        let (re, l) = (n.reynolds, 0.83);
        let cf = 0.075 / (re.ln() / 10f64.ln() - 2.0).powi(2);
        assert_relative_eq!(n.first_cell_height, 2.4 * l / (re * (cf / 2.0).sqrt()), max_relative = 1e-12);
        assert_relative_eq!(n.bl_thickness, 0.035 * l / re.powf(1.0 / 7.0), max_relative = 1e-12);
    }

    #[test]
    fn invalid_conditions_name_the_field() {
        for (f, name) in [
            (FlowConditions::new(0.0, 1005.0, 1e-3, 1.0), "speed V"),
            (FlowConditions::new(0.5, -1.0, 1e-3, 1.0), "density rho"),
            (FlowConditions::new(0.5, 1005.0, f64::INFINITY, 1.0), "viscosity mu"),
            (FlowConditions::new(0.5, 1005.0, 1e-3, 0.0), "y_plus"),
        ] {
            let e = f.unwrap_err().to_string();
            assert!(e.contains(name), "{e}");
        }
        let slow = FlowConditions::new(1e-6, 1005.0, 1e-3, 1.0).unwrap();
        assert!(IttcNumbers::new(0.83, &slow).unwrap_err().to_string().contains("Re > 100"));
    }
}
