//! The paper's kinematic model of the stitch patterns and its presets.
//!
//! The contact point in the nozzle frame is a sum of a few harmonic motions
//!
//! ```text
//! x(t) + i y(t) = sum_j alpha_j cos(omega^x_j t + phi^x_j)
//!               + i sum_j beta_j cos(omega^y_j t + phi^y_j),
//! ```
//!
//! and the pattern on the belt is its unfolding (see [`super::trace`]). The presets
//! transcribe the seed paper's table `table:kinematic` with every frequency expressed in
//! units of the steady-coiling frequency `Omega^_c` (the table's starred frequency, the
//! one locked to `Omega^_c`, becomes the unit; e.g. alternating loops `1, 1/2, 3/2*`
//! become `2/3, 1/3, 1`). Phases are relative to the highest-frequency mode, as in the
//! paper. One row had to be reinterpreted:
//!
//! * **translated coiling**: the table gives `phi^x = phi^y = 0`, which read literally
//!   is a straight diagonal segment; the text describes near-circular loops, so the
//!   preset uses `phi^x = pi/2` (the quarter-period shift of the double-coiling row).
//! * **alternating loops**: with the table's `phi^x_1 = +pi/2` (and the belt moving
//!   towards +x as in `X = x + (t - t*) V`) the trace is a row of open arcs with hooks,
//!   not loops; with `phi^x_1 = -pi/2` it is the paper's pattern, closed loops laid
//!   alternately on either side of a sinuous centre line. The sign of a phase is a
//!   convention (time reversal is equivalent to reversing the belt); the other rows
//!   look right with the table's signs (e.g. the W pattern shows its W-shaped folds
//!   only with them), so the convention is not uniform across the table and the
//!   alternating-loops sign is flipped. The classifier does not depend on either
//!   choice.
//!
//! The table's belt speed `V` refers to its own frequency unit; [`Preset::typical_belt_speed`]
//! rescales it so that the belt advance per period, hence the drawn shape, is the table's.

use super::record::ContactRecord;
use crate::error::{Result, StitchError};
use rand::Rng;
use rand_distr_lite::standard_normal;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

/// One harmonic term `amplitude * cos(omega t + phase)`, `omega` in units of `Omega^_c`
/// in a [`Preset`] and in absolute units in a [`ModeSet`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// Angular frequency.
    pub omega: f64,
    /// Amplitude.
    pub amplitude: f64,
    /// Phase (rad).
    pub phase: f64,
}

const fn m(omega: f64, amplitude: f64, phase: f64) -> Mode {
    Mode {
        omega,
        amplitude,
        phase,
    }
}

/// A named pattern of the kinematic model (frequencies in units of `Omega^_c`).
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// Name, equal to the classifier's label of the pattern.
    pub name: &'static str,
    /// Longitudinal terms (`alpha_j`, `omega^x_j`, `phi^x_j`).
    pub x: &'static [Mode],
    /// Transverse terms (`beta_j`, `omega^y_j`, `phi^y_j`).
    pub y: &'static [Mode],
    /// The table's belt speed `V`, in the table's own frequency unit.
    pub table_belt_speed: f64,
    /// The table's frequency unit (its peak of largest amplitude) in units of `Omega^_c`.
    pub table_unit: f64,
}

const THIRD: f64 = 1.0 / 3.0;

/// The presets, in the order of the paper's table.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "translated_coiling",
        x: &[m(1.0, 1.0, FRAC_PI_2)],
        y: &[m(1.0, 1.0, 0.0)],
        table_belt_speed: 0.5,
        table_unit: 1.0,
    },
    Preset {
        name: "meanders",
        x: &[m(2.0, 0.2, 0.0)],
        y: &[m(1.0, 1.0, FRAC_PI_4)],
        table_belt_speed: 1.4,
        table_unit: 1.0,
    },
    Preset {
        name: "alternating_loops",
        x: &[m(2.0 * THIRD, 1.0, -FRAC_PI_2)],
        y: &[m(THIRD, 0.5, 0.0), m(1.0, 0.5, 0.0)],
        table_belt_speed: 0.33,
        table_unit: 2.0 * THIRD,
    },
    Preset {
        name: "double_coiling",
        x: &[m(0.5, 0.5, FRAC_PI_2), m(1.0, 1.5, FRAC_PI_2)],
        y: &[m(0.5, 0.1, 0.0), m(1.0, 1.5, 0.0)],
        table_belt_speed: 0.5,
        table_unit: 1.0,
    },
    Preset {
        name: "double_meanders",
        x: &[m(0.5, 1.0, FRAC_PI_4)],
        y: &[m(1.0, 1.5, 0.0)],
        table_belt_speed: 0.75,
        table_unit: 1.0,
    },
    Preset {
        name: "stretched_coiling",
        x: &[m(0.5, 1.0, FRAC_PI_2), m(1.0, 0.1, FRAC_PI_2)],
        y: &[m(0.5, 0.5, 0.0), m(1.0, 0.1, 0.0)],
        table_belt_speed: 0.6,
        table_unit: 0.5,
    },
    Preset {
        name: "w_pattern",
        x: &[m(0.5, 1.0, FRAC_PI_2), m(1.0, 0.2, FRAC_PI_2)],
        y: &[m(0.5, 0.2, 0.0), m(1.0, 0.5, 0.0)],
        table_belt_speed: 0.7,
        table_unit: 0.5,
    },
    // Not in the paper's table: the planar fold of the model (docs/validation.md,
    // Planar folding), its harmonics' median amplitudes and phases over the 416
    // side-kicks windows of the Pi3 = 0 diagram at Pi1 = 670 (phi_2 - 2 phi_1 = 0.98,
    // phi_3 - 3 phi_1 = 1.90, written relative to the highest mode), at the median
    // fold frequency 0.6 Omega^_c; no transverse motion.
    Preset {
        name: "side_kicks",
        x: &[m(0.6, 1.0, -0.633), m(1.2, 0.32, -0.287), m(1.8, 0.15, 0.0)],
        y: &[],
        table_belt_speed: 0.5,
        table_unit: 0.6,
    },
    Preset {
        name: "catenary",
        x: &[],
        y: &[],
        table_belt_speed: 1.0,
        table_unit: 1.0,
    },
];

/// Look a preset up by name.
pub fn preset(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}

/// Names of all presets, comma separated (for error messages and help).
pub fn preset_names() -> String {
    PRESETS
        .iter()
        .map(|p| p.name)
        .collect::<Vec<_>>()
        .join(", ")
}

impl Preset {
    /// Belt speed that reproduces the table's drawing for a given `Omega^_c`:
    /// `V = V_table * table_unit * Omega^_c` (same belt advance per radian of the
    /// dominant mode).
    pub fn typical_belt_speed(&self, omega_c: f64) -> f64 {
        self.table_belt_speed * self.table_unit * omega_c
    }

    /// The preset's modes with absolute frequencies for a given `Omega^_c`.
    pub fn modes(&self, omega_c: f64) -> ModeSet {
        let scale = |ms: &[Mode]| {
            ms.iter()
                .map(|q| m(q.omega * omega_c, q.amplitude, q.phase))
                .collect()
        };
        ModeSet {
            x: scale(self.x),
            y: scale(self.y),
        }
    }
}

/// A concrete kinematic motion (absolute frequencies).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModeSet {
    /// Longitudinal terms.
    pub x: Vec<Mode>,
    /// Transverse terms.
    pub y: Vec<Mode>,
}

impl ModeSet {
    /// Contact point `(x(t), y(t))` in the nozzle frame.
    pub fn eval(&self, t: f64) -> (f64, f64) {
        let s = |ms: &[Mode]| {
            ms.iter()
                .map(|q| q.amplitude * (q.omega * t + q.phase).cos())
                .sum::<f64>()
        };
        (s(&self.x), s(&self.y))
    }

    /// Largest amplitude of any term (0 for an empty set).
    pub fn max_amplitude(&self) -> f64 {
        self.x
            .iter()
            .chain(&self.y)
            .fold(0.0, |a, q| a.max(q.amplitude))
    }

    /// Smallest non-zero frequency (`None` for an empty set).
    pub fn min_omega(&self) -> Option<f64> {
        self.x
            .iter()
            .chain(&self.y)
            .map(|q| q.omega)
            .filter(|&w| w > 0.0)
            .min_by(f64::total_cmp)
    }

    /// Perturbed copy: every *distinct* frequency is multiplied by its own factor
    /// `1 + u`, `|u| <= freq_jitter` (terms sharing a frequency, like the x and y of a
    /// coil, keep sharing it), and every amplitude by `1 + u'`, `|u'| <= amp_jitter`.
    pub fn jittered<R: Rng>(&self, rng: &mut R, freq_jitter: f64, amp_jitter: f64) -> ModeSet {
        let mut distinct: Vec<(f64, f64)> = Vec::new();
        let mut factor = |w: f64, rng: &mut R| {
            if let Some(&(_, f)) = distinct
                .iter()
                .find(|(d, _)| (d - w).abs() <= 1e-12 * w.abs())
            {
                return f;
            }
            let f = 1.0 + freq_jitter * (2.0 * rng.random::<f64>() - 1.0);
            distinct.push((w, f));
            f
        };
        let mut out = self.clone();
        for q in out.x.iter_mut().chain(out.y.iter_mut()) {
            q.omega *= factor(q.omega, rng);
            q.amplitude *= 1.0 + amp_jitter * (2.0 * rng.random::<f64>() - 1.0);
        }
        out
    }

    /// Sample the motion as a contact record: `n` samples at `t_i = i dt`, the motion
    /// evaluated at `t_i + t_offset` (a random offset is a random overall phase), plus
    /// independent Gaussian noise of standard deviation `noise` on x and y, with
    /// constant `h` and belt speed `v`.
    #[allow(clippy::too_many_arguments)]
    pub fn record<R: Rng>(
        &self,
        n: usize,
        dt: f64,
        t_offset: f64,
        h: f64,
        v: f64,
        noise: f64,
        rng: &mut R,
    ) -> ContactRecord {
        let mut rec = ContactRecord::default();
        for i in 0..n {
            let t = i as f64 * dt;
            let (mut x, mut y) = self.eval(t + t_offset);
            if noise > 0.0 {
                x += noise * standard_normal(rng);
                y += noise * standard_normal(rng);
            }
            rec.push(t, x, y, h, v);
        }
        rec
    }
}

/// Default sampling step for a given `Omega^_c`: a window of 2000 samples then spans 15
/// periods of the slowest mode of the presets, `Omega^_c / 3`
/// (`2000 dt = 15 * 6 pi / Omega^_c`, i.e. `dt ~ 0.141 / Omega^_c`).
pub fn default_dt(omega_c: f64) -> f64 {
    15.0 * 6.0 * std::f64::consts::PI / omega_c / 2000.0
}

/// Gaussian sampling without an extra dependency.
mod rand_distr_lite {
    use rand::Rng;

    /// One standard normal deviate (Box–Muller).
    pub fn standard_normal<R: Rng>(rng: &mut R) -> f64 {
        let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
        let u2: f64 = rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

pub use rand_distr_lite::standard_normal as gaussian;

/// A synthetic contact record from a preset (`stitch kinematic`); `None` fields take
/// the defaults written on them.
#[derive(Clone, Debug)]
pub struct Synthesis {
    /// Preset name (see [`preset_names`]).
    pub pattern: String,
    /// Steady-coiling frequency `Omega^_c` (the presets' frequencies are multiples of it).
    pub omega_c: f64,
    /// Belt speed (default: the paper's table value, rescaled to `Omega^_c`).
    pub belt_speed: Option<f64>,
    /// Sampling step (default [`default_dt`]).
    pub dt: Option<f64>,
    /// Duration (default: 6000 sampling steps).
    pub duration: Option<f64>,
    /// Fall height written in the `h` column.
    pub height: f64,
    /// Standard deviation of Gaussian noise added to x and y.
    pub noise: f64,
    /// Seed of the noise.
    pub seed: u64,
}

/// Largest number of samples [`Synthesis::record`] makes.
pub const MAX_SAMPLES: usize = 50_000_000;

impl Synthesis {
    /// The record, its preset, belt speed and sampling step. Bad values are errors
    /// naming the command-line option.
    pub fn record(&self) -> Result<(ContactRecord, &'static Preset, f64, f64)> {
        use rand::SeedableRng;
        let p = preset(&self.pattern).ok_or_else(|| {
            StitchError::invalid(
                "--pattern",
                format!(
                    "unknown pattern `{}` (one of: {})",
                    self.pattern,
                    preset_names()
                ),
            )
        })?;
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(StitchError::invalid(
                    name,
                    format!("{v} must be a positive number"),
                ))
            }
        };
        let omega_c = positive("--omega-c", self.omega_c)?;
        let dt = positive("--dt", self.dt.unwrap_or_else(|| default_dt(omega_c)))?;
        let duration = positive("--duration", self.duration.unwrap_or(6000.0 * dt))?;
        let v = self
            .belt_speed
            .unwrap_or_else(|| p.typical_belt_speed(omega_c));
        if !v.is_finite() {
            return Err(StitchError::invalid("--belt-speed", "must be finite"));
        }
        if !self.noise.is_finite() || self.noise < 0.0 || !self.height.is_finite() {
            return Err(StitchError::invalid(
                "--noise/--height",
                "must be finite, noise >= 0",
            ));
        }
        let n = (duration / dt).floor() as usize + 1;
        if n > MAX_SAMPLES {
            return Err(StitchError::invalid("--duration", "more than 5e7 samples"));
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
        let rec = p
            .modes(omega_c)
            .record(n, dt, 0.0, self.height, v, self.noise, &mut rng);
        Ok((rec, p, v, dt))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_synthesis_takes_its_defaults_and_names_bad_options() {
        let s = Synthesis {
            pattern: "meanders".into(),
            omega_c: 2.0,
            belt_speed: None,
            dt: None,
            duration: None,
            height: 1.0,
            noise: 0.0,
            seed: 1,
        };
        let (rec, p, v, dt) = s.record().unwrap();
        assert_eq!(p.name, "meanders");
        assert_eq!(dt, default_dt(2.0));
        assert_eq!(v, p.typical_belt_speed(2.0));
        assert_eq!(rec.len(), 6001);
        assert!(rec.v.iter().all(|&x| x == v) && rec.h.iter().all(|&x| x == 1.0));
        for (bad, field) in [
            (
                Synthesis {
                    pattern: "spirals".into(),
                    ..s.clone()
                },
                "--pattern",
            ),
            (
                Synthesis {
                    omega_c: 0.0,
                    ..s.clone()
                },
                "--omega-c",
            ),
            (
                Synthesis {
                    dt: Some(-1.0),
                    ..s.clone()
                },
                "--dt",
            ),
            (
                Synthesis {
                    duration: Some(1e12),
                    ..s.clone()
                },
                "--duration",
            ),
            (
                Synthesis {
                    belt_speed: Some(f64::NAN),
                    ..s.clone()
                },
                "--belt-speed",
            ),
            (
                Synthesis {
                    noise: -1.0,
                    ..s.clone()
                },
                "--noise",
            ),
        ] {
            let e = bad.record().unwrap_err().to_string();
            assert!(e.contains(field), "{field}: {e}");
        }
    }

    #[test]
    fn presets_are_normalised_to_omega_c() {
        for p in PRESETS {
            // Each non-empty preset has a term locked to Omega_c (frequency 1), but
            // side kicks, whose fold is not locked to it.
            if p.name != "side_kicks" && (!p.x.is_empty() || !p.y.is_empty()) {
                assert!(
                    p.x.iter().chain(p.y).any(|q| (q.omega - 1.0).abs() < 1e-12),
                    "{}",
                    p.name
                );
            }
            assert!(preset(p.name).is_some());
        }
        assert!(preset("nope").is_none());
        assert!(preset_names().contains("w_pattern"));
    }

    #[test]
    fn translated_coiling_is_a_circle() {
        let ms = preset("translated_coiling").unwrap().modes(1.3);
        for i in 0..50 {
            let (x, y) = ms.eval(i as f64 * 0.37);
            assert!((x.hypot(y) - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn jitter_keeps_shared_frequencies_shared() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let ms = preset("double_coiling").unwrap().modes(1.0);
        let j = ms.jittered(&mut rng, 0.02, 0.2);
        assert_eq!(j.x[1].omega, j.y[1].omega);
        assert_eq!(j.x[0].omega, j.y[0].omega);
        assert!(j.x.iter().all(|q| (q.omega - 1.0).abs() <= 0.51));
        let r = j.record(100, 0.1, 0.5, 1.0, 0.3, 0.01, &mut rng);
        assert_eq!(r.len(), 100);
        assert!((r.uniform_dt().unwrap() - 0.1).abs() < 1e-12);
        let mean: f64 = (0..20000).map(|_| gaussian(&mut rng)).sum::<f64>() / 20000.0;
        assert!(mean.abs() < 0.03);
    }
}
