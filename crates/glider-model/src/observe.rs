//! What a glider measures: outputs as functions of the state `x, z, theta, Omega2, v1, v3`
//! with their exact partial derivatives (docs/model.md, "Outputs").
//!
//! The observation model sits at the seam between the dynamics and everything that uses
//! outputs (sensitivities, Fisher information, design, identification): an output
//! sensitivity is `dy/dp = (dh/dx) S` with `S = dx/dp` the state sensitivity, so only the
//! gradient `dh/dx` of each output is needed. Built in ([`Output`]):
//!
//! ```text
//! omega2 = Omega2 (rad/s)     v1, v3 (m/s)       theta (rad)     depth = z (m, positive down)
//! speed  = V = sqrt(v1^2 + v3^2) (m/s)           alpha = atan2(v3, v1) (rad)
//! w      = z' = -v1 sin(theta) + v3 cos(theta)   (vertical speed, m/s, positive down)
//! ```
//!
//! The depth is the state z itself: its offset is the depth at t = 0, `z(0) = depth0`, which
//! the experiment either knows or estimates (z enters no other equation, so `dz/d depth0 = 1`).
use crate::Scalar;
use crate::twin::NS;
use std::fmt;
use std::str::FromStr;

/// A built-in output of the twin-engine glider.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Output {
    /// Pitch rate Omega2 (rad/s).
    Omega2,
    /// Body velocity v1 (m/s).
    V1,
    /// Body velocity v3 (m/s).
    V3,
    /// Pitch theta (rad), e.g. from an attitude sensor.
    Theta,
    /// Depth z (m, positive down), e.g. from a pressure sensor.
    Depth,
    /// Speed through water V = sqrt(v1^2 + v3^2) (m/s), e.g. from a DVL or flow meter.
    Speed,
    /// Angle of attack alpha = atan2(v3, v1) (rad).
    Alpha,
    /// Vertical speed w = z' = -v1 sin(theta) + v3 cos(theta) (m/s, positive down).
    W,
}

impl Output {
    /// Every built-in output.
    pub const ALL: [Output; 8] =
        [Self::Omega2, Self::V1, Self::V3, Self::Theta, Self::Depth, Self::Speed, Self::Alpha, Self::W];

    /// The outputs of the report and of every default: `omega2, v1, v3`.
    pub const REPORT: [Output; 3] = [Self::Omega2, Self::V1, Self::V3];

    /// The name used on the command line and in CSV headers.
    pub fn name(self) -> &'static str {
        match self {
            Self::Omega2 => "omega2",
            Self::V1 => "v1",
            Self::V3 => "v3",
            Self::Theta => "theta",
            Self::Depth => "depth",
            Self::Speed => "speed",
            Self::Alpha => "alpha",
            Self::W => "w",
        }
    }

    /// The SI unit of the output.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Omega2 => "rad/s",
            Self::Theta | Self::Alpha => "rad",
            Self::Depth => "m",
            Self::V1 | Self::V3 | Self::Speed | Self::W => "m/s",
        }
    }

    /// The output at the state `y = (x, z, theta, Omega2, v1, v3)`.
    #[inline]
    pub fn value<T: Scalar>(self, y: &[T; NS]) -> T {
        let (theta, v1, v3) = (y[2], y[4], y[5]);
        match self {
            Self::Omega2 => y[3],
            Self::V1 => v1,
            Self::V3 => v3,
            Self::Theta => theta,
            Self::Depth => y[1],
            Self::Speed => (v1 * v1 + v3 * v3).sqrt(),
            Self::Alpha => v3.atan2(v1),
            Self::W => {
                let (s, c) = theta.sin_cos();
                -v1 * s + v3 * c
            }
        }
    }

    /// The gradient `dh/dy` of the output at the state `y` (exact).
    #[inline]
    pub fn gradient<T: Scalar>(self, y: &[T; NS]) -> [T; NS] {
        let zero = T::from(0.0);
        let mut g = [zero; NS];
        let (theta, v1, v3) = (y[2], y[4], y[5]);
        match self {
            Self::Omega2 => g[3] = T::from(1.0),
            Self::V1 => g[4] = T::from(1.0),
            Self::V3 => g[5] = T::from(1.0),
            Self::Theta => g[2] = T::from(1.0),
            Self::Depth => g[1] = T::from(1.0),
            Self::Speed => {
                let inv_v = (v1 * v1 + v3 * v3).sqrt().recip();
                g[4] = v1 * inv_v;
                g[5] = v3 * inv_v;
            }
            Self::Alpha => {
                let inv_vsq = (v1 * v1 + v3 * v3).recip();
                g[4] = -v3 * inv_vsq;
                g[5] = v1 * inv_vsq;
            }
            Self::W => {
                let (s, c) = theta.sin_cos();
                g[2] = -v1 * c - v3 * s;
                g[4] = -s;
                g[5] = c;
            }
        }
        g
    }
}

impl fmt::Display for Output {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown output name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown output `{0}` (known: omega2, v1, v3, theta, depth, speed, alpha, w)")]
pub struct UnknownOutput(pub String);

impl FromStr for Output {
    type Err = UnknownOutput;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL.into_iter().find(|o| o.name() == s.trim()).ok_or_else(|| UnknownOutput(s.trim().to_string()))
    }
}

/// Outputs as functions of the state with exact partials: the trait at the seam between the
/// dynamics and what uses outputs. [`OutputSet`] (a list of built-in outputs) is the
/// implementation every command uses; a sensor with another characteristic is a new type.
pub trait ObservationModel {
    /// Number of outputs.
    fn len(&self) -> usize;
    /// Whether there are no outputs.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The name of output `i`.
    fn name(&self, i: usize) -> &str;
    /// Output `i` at the state `y`.
    fn value<T: Scalar>(&self, i: usize, y: &[T; NS]) -> T;
    /// The gradient of output `i` with respect to the state at `y`.
    fn gradient<T: Scalar>(&self, i: usize, y: &[T; NS]) -> [T; NS];
}

/// A list of distinct built-in outputs, in the order of the data columns and noise values.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct OutputSet(Vec<Output>);

impl Default for OutputSet {
    /// `omega2, v1, v3`.
    fn default() -> Self {
        Self(Output::REPORT.to_vec())
    }
}

/// An output set that is empty or lists an output twice.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum OutputSetError {
    /// Unknown name.
    #[error(transparent)]
    Unknown(#[from] UnknownOutput),
    /// No outputs.
    #[error("no outputs given: list at least one of omega2, v1, v3, theta, depth, speed, alpha, w")]
    Empty,
    /// An output listed twice.
    #[error("output `{0}` is listed twice")]
    Repeated(&'static str),
}

impl OutputSet {
    /// A set of distinct outputs (at least one).
    pub fn new(outputs: &[Output]) -> Result<Self, OutputSetError> {
        if outputs.is_empty() {
            return Err(OutputSetError::Empty);
        }
        for (i, o) in outputs.iter().enumerate() {
            if outputs[..i].contains(o) {
                return Err(OutputSetError::Repeated(o.name()));
            }
        }
        Ok(Self(outputs.to_vec()))
    }

    /// The outputs, in order.
    pub fn outputs(&self) -> &[Output] {
        &self.0
    }

    /// The names, in order.
    pub fn names(&self) -> Vec<&'static str> {
        self.0.iter().map(|o| o.name()).collect()
    }

    /// Whether the set contains `o`.
    pub fn contains(&self, o: Output) -> bool {
        self.0.contains(&o)
    }

    /// Whether this is the report's set `omega2, v1, v3` in that order.
    pub fn is_report(&self) -> bool {
        self.0 == Output::REPORT
    }

    /// All outputs at the state `y`.
    pub fn values(&self, y: &[f64; NS]) -> Vec<f64> {
        self.0.iter().map(|o| o.value(y)).collect()
    }
}

impl FromStr for OutputSet {
    type Err = OutputSetError;
    /// A comma-separated list such as `theta,depth,speed`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let list: Vec<Output> =
            s.split(',').filter(|p| !p.trim().is_empty()).map(str::parse).collect::<Result<_, _>>()?;
        Self::new(&list)
    }
}

impl fmt::Display for OutputSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.names().join(","))
    }
}

impl ObservationModel for OutputSet {
    fn len(&self) -> usize {
        self.0.len()
    }
    fn name(&self, i: usize) -> &str {
        self.0[i].name()
    }
    #[inline]
    fn value<T: Scalar>(&self, i: usize, y: &[T; NS]) -> T {
        self.0[i].value(y)
    }
    #[inline]
    fn gradient<T: Scalar>(&self, i: usize, y: &[T; NS]) -> [T; NS] {
        self.0[i].gradient(y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::{Derivative, DualSVec64};
    use proptest::prelude::*;

    type D1 = DualSVec64<1>;

    #[test]
    fn names_parse_and_sets_reject_repeats() {
        for o in Output::ALL {
            assert_eq!(o.name().parse::<Output>().unwrap(), o);
        }
        assert_eq!("theta, depth,speed".parse::<OutputSet>().unwrap().names(), ["theta", "depth", "speed"]);
        assert!("theta,theta".parse::<OutputSet>().unwrap_err().to_string().contains("twice"));
        assert!("pitch".parse::<OutputSet>().unwrap_err().to_string().contains("unknown output `pitch`"));
        assert_eq!("".parse::<OutputSet>(), Err(OutputSetError::Empty));
        assert!(OutputSet::default().is_report());
    }

    proptest! {
        /// Every gradient equals the derivative by dual numbers (to 1e-14) and central finite
        /// differences (step 1e-6: truncation error O(1e-12) times the third derivative, here
        /// at most O(10); bound 1e-8).
        #[test]
        fn gradients_are_exact(theta in -1.2f64..1.2, om in -0.3f64..0.3, v1 in 0.05f64..1.0, v3 in -0.2f64..0.2) {
            let y = [3.0, 7.0, theta, om, v1, v3];
            for o in Output::ALL {
                let g = o.gradient(&y);
                for i in 0..NS {
                    let yd: [D1; NS] = std::array::from_fn(|r| {
                        if r == i { D1::new(y[r], Derivative::some([1.0].into())) } else { D1::from(y[r]) }
                    });
                    let exact = o.value(&yd).eps.0.map_or(0.0, |e| e[0]);
                    prop_assert!((g[i] - exact).abs() <= 1e-14 * (1.0 + exact.abs()), "{o} d/dy{i}");
                    let h = 1e-6;
                    let (mut p, mut m) = (y, y);
                    p[i] += h;
                    m[i] -= h;
                    let fd = (o.value(&p) - o.value(&m)) / (2.0 * h);
                    prop_assert!((g[i] - fd).abs() <= 1e-8, "{o} d/dy{i}: {} vs {fd}", g[i]);
                }
            }
        }
    }
}
