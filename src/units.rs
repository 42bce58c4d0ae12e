//! Units and dimensionless groups (docs/model.md, Units and groups; seed eq. (1),
//! (2)).
//!
//! Simulations run with `rho = mu = g = 1`. Scales: `L* = (nu^2/g)^(1/3)`,
//! `T* = (nu/g^2)^(1/3)`, `U* = (nu g)^(1/3)`. Groups:
//! `Pi1 = (nu^5 / (g Q^3))^(1/5)`, `Pi2 = (nu Q / (g d^4))^(1/4)`,
//! `Pi3 = gamma d^2 / (rho nu Q)`.

use crate::error::{Result, StitchError, require_positive as positive};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A fluid and a nozzle in SI units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Physical {
    /// Kinematic viscosity `nu` (m^2/s).
    pub nu: f64,
    /// Density `rho` (kg/m^3).
    pub rho: f64,
    /// Surface tension `gamma` (N/m).
    pub gamma: f64,
    /// Nozzle diameter `d` (m).
    pub diameter: f64,
    /// Volumetric flow rate `Q` (m^3/s).
    pub flow_rate: f64,
    /// Gravity `g` (m/s^2).
    pub g: f64,
}

/// Length, time and velocity scales.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Scales {
    /// `L* = (nu^2 / g)^(1/3)` (m).
    pub length: f64,
    /// `T* = (nu / g^2)^(1/3)` (s).
    pub time: f64,
    /// `U* = L* / T* = (nu g)^(1/3)` (m/s).
    pub velocity: f64,
}

/// The dimensionless nozzle and fluid (with `rho = mu = g = 1`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Dimensionless {
    /// Nozzle diameter `d^`.
    pub diameter: f64,
    /// Flow rate `Q^`.
    pub flow_rate: f64,
    /// Surface tension `gamma^`.
    pub gamma: f64,
}

/// The three groups.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Groups {
    /// `Pi1 = (nu^5 / (g Q^3))^(1/5)`: viscosity against gravity at the flow rate.
    pub pi1: f64,
    /// `Pi2 = (nu Q / (g d^4))^(1/4)`: the nozzle's size.
    pub pi2: f64,
    /// `Pi3 = gamma d^2 / (rho nu Q)`: surface tension.
    pub pi3: f64,
}

impl Physical {
    /// The silicone-oil experiments of Morris et al. (2008): `nu = 0.0277 m^2/s`,
    /// `rho = 1000 kg/m^3`, `gamma = 0.0215 N/m`, `d = 8 mm`, `rho Q = 0.0270 g/s`.
    pub fn morris_2008() -> Self {
        Physical {
            nu: 0.0277,
            rho: 1000.0,
            gamma: 0.0215,
            diameter: 8e-3,
            flow_rate: 0.0270e-3 / 1000.0,
            g: 9.81,
        }
    }

    /// Check every field is physical.
    pub fn validate(&self) -> Result<()> {
        positive("nu", self.nu)?;
        positive("rho", self.rho)?;
        positive("diameter", self.diameter)?;
        positive("flow_rate", self.flow_rate)?;
        positive("g", self.g)?;
        if !(self.gamma.is_finite() && self.gamma >= 0.0) {
            return Err(StitchError::invalid("gamma", "must be >= 0"));
        }
        Ok(())
    }

    /// `L*`, `T*`, `U*`.
    pub fn scales(&self) -> Scales {
        Scales {
            length: (self.nu * self.nu / self.g).cbrt(),
            time: (self.nu / (self.g * self.g)).cbrt(),
            velocity: (self.nu * self.g).cbrt(),
        }
    }

    /// Dimensionless nozzle and fluid.
    pub fn to_dimensionless(&self) -> Result<Dimensionless> {
        self.validate()?;
        let s = self.scales();
        Ok(Dimensionless {
            diameter: self.diameter / s.length,
            flow_rate: self.flow_rate / (s.length * s.length * s.velocity),
            gamma: self.gamma / (self.rho * s.length.powi(3) / (s.time * s.time)),
        })
    }

    /// The groups computed from the physical values.
    pub fn groups(&self) -> Groups {
        let (nu, g, q, d) = (self.nu, self.g, self.flow_rate, self.diameter);
        Groups {
            pi1: (nu.powi(5) / (g * q.powi(3))).powf(0.2),
            pi2: (nu * q / (g * d.powi(4))).powf(0.25),
            pi3: self.gamma * d * d / (self.rho * nu * q),
        }
    }

    /// A height in metres to `H^`.
    pub fn height_to_dimensionless(&self, h: f64) -> f64 {
        h / self.scales().length
    }
    /// `H^` to metres.
    pub fn height_to_physical(&self, h: f64) -> f64 {
        h * self.scales().length
    }
    /// A belt speed in m/s to `V^`.
    pub fn speed_to_dimensionless(&self, v: f64) -> f64 {
        v / self.scales().velocity
    }
    /// `V^` to m/s.
    pub fn speed_to_physical(&self, v: f64) -> f64 {
        v * self.scales().velocity
    }
    /// An angular frequency in rad/s to `Omega^`.
    pub fn frequency_to_dimensionless(&self, w: f64) -> f64 {
        w * self.scales().time
    }
}

impl Dimensionless {
    /// From the groups: `Q^ = Pi1^(-5/3)`, `d^ = Q^^(1/4) / Pi2`, `gamma^ = Pi3 Q^ / d^^2`.
    pub fn from_groups(g: Groups) -> Result<Self> {
        positive("pi1", g.pi1)?;
        positive("pi2", g.pi2)?;
        if !(g.pi3.is_finite() && g.pi3 >= 0.0) {
            return Err(StitchError::invalid("pi3", "must be >= 0"));
        }
        let q = g.pi1.powf(-5.0 / 3.0);
        let d = q.powf(0.25) / g.pi2;
        Ok(Dimensionless {
            diameter: d,
            flow_rate: q,
            gamma: g.pi3 * q / (d * d),
        })
    }

    /// The groups (with `nu = g = rho = 1`).
    pub fn groups(&self) -> Groups {
        let (q, d) = (self.flow_rate, self.diameter);
        Groups {
            pi1: q.powf(-0.6),
            pi2: q.powf(0.25) / d,
            pi3: self.gamma * d * d / q,
        }
    }

    /// Nozzle area `A0 = pi d^2 / 4`.
    pub fn nozzle_area(&self) -> f64 {
        PI * self.diameter * self.diameter / 4.0
    }

    /// Ejection speed `U0 = Q / A0`.
    pub fn u0(&self) -> f64 {
        self.flow_rate / self.nozzle_area()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn morris_2008_dimensionless_values() {
        let p = Physical::morris_2008();
        let d = p.to_dimensionless().unwrap();
        assert!((d.diameter - 0.187).abs() < 0.0005, "d^ = {}", d.diameter);
        assert!(
            (d.flow_rate / 22.9e-6 - 1.0).abs() < 0.005,
            "Q^ = {}",
            d.flow_rate
        );
        assert!(
            (d.gamma / 1.20e-3 - 1.0).abs() < 0.005,
            "gamma^ = {}",
            d.gamma
        );
        let g = p.groups();
        assert!((g.pi1 - 609.0).abs() < 2.0, "Pi1 = {}", g.pi1);
        assert!((g.pi2 - 0.370).abs() < 0.002, "Pi2 = {}", g.pi2);
        assert!((g.pi3 - 1.83).abs() < 0.01, "Pi3 = {}", g.pi3);
        // 8.34e-4 = Q^ / (pi d^2 / 4) with the rounded d^ = 0.187 and Q^ = 22.9e-6 of
        // docs/model.md, Units and groups; the unrounded groups give 8.29e-4.
        assert!((d.u0() / 8.34e-4 - 1.0).abs() < 0.01, "U0 = {}", d.u0());
        // The groups agree whichever way they are computed, and invert.
        let g2 = d.groups();
        for (a, b) in [(g.pi1, g2.pi1), (g.pi2, g2.pi2), (g.pi3, g2.pi3)] {
            assert!((a / b - 1.0).abs() < 1e-12);
        }
        let back = Dimensionless::from_groups(g).unwrap();
        assert!((back.diameter / d.diameter - 1.0).abs() < 1e-12);
        assert!((back.flow_rate / d.flow_rate - 1.0).abs() < 1e-12);
        assert!((back.gamma / d.gamma - 1.0).abs() < 1e-12);
    }

    #[test]
    fn conversions_round_trip() {
        let p = Physical::morris_2008();
        let h = p.height_to_dimensionless(0.05);
        assert!((p.height_to_physical(h) - 0.05).abs() < 1e-15);
        let v = p.speed_to_dimensionless(0.01);
        assert!((p.speed_to_physical(v) - 0.01).abs() < 1e-15);
    }

    #[test]
    fn bad_values_name_the_field() {
        let mut p = Physical::morris_2008();
        p.nu = -1.0;
        let e = p.to_dimensionless().unwrap_err().to_string();
        assert!(e.contains("`nu`"), "{e}");
        let e = Dimensionless::from_groups(Groups {
            pi1: 610.0,
            pi2: f64::NAN,
            pi3: 0.0,
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("`pi2`"), "{e}");
    }
}
