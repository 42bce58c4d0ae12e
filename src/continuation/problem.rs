//! One steady-coiling problem: the fluid and nozzle (the groups `Pi1, Pi2, Pi3`), the
//! fall height, the constitutive switches, and the parameter a continuation follows.

use super::equations::Law;
use super::error::{ContinuationError, Result};
use crate::units::{Dimensionless, Groups};
use serde::{Deserialize, Serialize};

/// Everything that defines a steady-coiling problem.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Setting {
    /// `Pi1 = (nu^5 / (g Q^3))^(1/5)`.
    pub pi1: f64,
    /// `Pi2 = (nu Q / (g d^4))^(1/4)`.
    pub pi2: f64,
    /// `Pi3 = gamma d^2 / (rho nu Q)`.
    pub pi3: f64,
    /// Fall height `H^` (nozzle exit above the plate).
    pub height: f64,
    /// Constitutive switches.
    pub law: Law,
}

/// A parameter that a continuation can follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Param {
    /// The fall height `H^`.
    Height,
    /// `Pi1` (the flow rate, at fixed `Pi2` and `Pi3`).
    Pi1,
    /// `Pi3` (surface tension).
    Pi3,
}

impl Param {
    /// Name used in messages and files.
    pub fn name(self) -> &'static str {
        match self {
            Param::Height => "H^",
            Param::Pi1 => "Pi1",
            Param::Pi3 => "Pi3",
        }
    }
}

/// The coefficients the equations use (dimensionless, `rho = mu = g = 1`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Coefficients {
    /// Flow rate `Q = Pi1^(-5/3)`.
    pub flow_rate: f64,
    /// Surface tension `gamma = Pi3 Q / d^2`.
    pub gamma: f64,
    /// Exit speed `U0 = Q / (pi d^2 / 4)`, `d = Q^(1/4) / Pi2`.
    pub u0: f64,
    /// Fall height.
    pub height: f64,
}

impl Coefficients {
    /// Componentwise `(self - other) / step`.
    fn difference(&self, other: &Coefficients, step: f64) -> Coefficients {
        Coefficients {
            flow_rate: (self.flow_rate - other.flow_rate) / step,
            gamma: (self.gamma - other.gamma) / step,
            u0: (self.u0 - other.u0) / step,
            height: (self.height - other.height) / step,
        }
    }
}

impl Setting {
    /// The paper's validation case (`Pi1 = 610, Pi2 = 0.37`) at `Pi3`, height `h`.
    pub fn paper(pi3: f64, height: f64) -> Self {
        Setting {
            pi1: 610.0,
            pi2: 0.37,
            pi3,
            height,
            law: Law::default(),
        }
    }

    /// Check the values (an error names the field).
    pub fn validate(&self) -> Result<()> {
        let pos = |f: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ContinuationError::invalid(
                    f,
                    format!("must be a positive number, got {v}"),
                ))
            }
        };
        pos("pi1", self.pi1)?;
        pos("pi2", self.pi2)?;
        pos("height", self.height)?;
        if !(self.pi3.is_finite() && self.pi3 >= 0.0) {
            return Err(ContinuationError::invalid(
                "pi3",
                format!("must be >= 0, got {}", self.pi3),
            ));
        }
        pos("twist_factor", self.law.twist_factor)?;
        for (f, v) in [("inertia", self.law.inertia), ("gravity", self.law.gravity)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ContinuationError::invalid(
                    f,
                    format!("must be >= 0, got {v}"),
                ));
            }
        }
        Ok(())
    }

    /// The coefficients of the equations, computed as [`crate::units`] does for the DVT.
    pub fn coefficients(&self) -> Coefficients {
        let d = Dimensionless::from_groups(Groups {
            pi1: self.pi1,
            pi2: self.pi2,
            pi3: self.pi3,
        })
        .unwrap_or(Dimensionless {
            diameter: f64::NAN,
            flow_rate: f64::NAN,
            gamma: f64::NAN,
        });
        Coefficients {
            flow_rate: d.flow_rate,
            gamma: d.gamma,
            u0: d.u0(),
            height: self.height,
        }
    }

    /// The value of parameter `p`.
    pub fn get(&self, p: Param) -> f64 {
        match p {
            Param::Height => self.height,
            Param::Pi1 => self.pi1,
            Param::Pi3 => self.pi3,
        }
    }

    /// A copy with parameter `p` set to `v`.
    pub fn with(&self, p: Param, v: f64) -> Setting {
        let mut s = *self;
        match p {
            Param::Height => s.height = v,
            Param::Pi1 => s.pi1 = v,
            Param::Pi3 => s.pi3 = v,
        }
        s
    }

    /// `d(coefficients) / d p` by central differences of the closed-form maps
    /// (relative step 1e-6: about 1e-11 relative accuracy, enough for Newton and the
    /// tangent).
    pub fn coefficient_derivatives(&self, p: Param) -> Coefficients {
        let v = self.get(p);
        let step = 1e-6 * v.abs().max(1e-3);
        // Pi3 >= 0: a one-sided difference at 0 (the maps are linear in Pi3).
        if p == Param::Pi3 && v - step < 0.0 {
            let a = self.with(p, v + step).coefficients();
            return a.difference(&self.coefficients(), step);
        }
        let a = self.with(p, v + step).coefficients();
        let b = self.with(p, v - step).coefficients();
        a.difference(&b, 2.0 * step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_match_the_units_module() {
        let s = Setting::paper(1.84, 0.86);
        let c = s.coefficients();
        let d = Dimensionless::from_groups(Groups {
            pi1: 610.0,
            pi2: 0.37,
            pi3: 1.84,
        })
        .unwrap();
        assert_eq!(c.flow_rate, d.flow_rate);
        assert_eq!(c.gamma, d.gamma);
        assert_eq!(c.u0, d.u0());
        // d gamma / d Pi3 = Q / d^2 exactly.
        let g = s.coefficient_derivatives(Param::Pi3);
        assert!((g.gamma / (d.flow_rate / (d.diameter * d.diameter)) - 1.0).abs() < 1e-8);
        assert_eq!(g.height, 0.0);
        // d Q / d Pi1 = -5/3 Q / Pi1.
        let g = s.coefficient_derivatives(Param::Pi1);
        assert!((g.flow_rate / (-5.0 / 3.0 * d.flow_rate / 610.0) - 1.0).abs() < 1e-8);
        let e = Setting::paper(-1.0, 1.0)
            .validate()
            .unwrap_err()
            .to_string();
        assert!(e.contains("`pi3`"), "{e}");
    }
}
