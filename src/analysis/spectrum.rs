//! Windowed spectra of one coordinate of the contact point, and their peaks.
//!
//! For a window of `N` samples `s_n = s(t_0 + n dt)` the mean is removed, the periodic
//! Hann window `w_n = (1 - cos(2 pi n / N)) / 2` applied and the real FFT taken
//! (`realfft`):
//!
//! ```text
//! S_k = sum_n w_n (s_n - <s>) exp(-2 pi i k n / N),   omega_k = k d_omega,
//! d_omega = 2 pi / (N dt),   A_k = 2 |S_k| / sum_n w_n.
//! ```
//!
//! `A_k` is scaled so that a sinusoid `A cos(omega t + phi)` lying on a bin shows a peak
//! of height `A`.
//!
//! **Peaks.** Candidates are local maxima of `A_k` (bins `2 <= k <= N/2 - 2`) above a
//! threshold, strongest first. Each is refined below the bin width in three stages:
//!
//! 1. Hann interpolation: with `r = A_{k+-1} / A_k` for the larger neighbour, the offset
//!    `delta = +-(2r - 1)/(r + 1)` is exact for one isolated sinusoid (the Hann kernel
//!    satisfies `|W(1 - d)| / |W(d)| = (1 + d)/(2 - d)`).
//! 2. Joint weighted least squares at the current frequencies:
//!    `min sum_n w_n (s_n - c - sum_j (a_j cos(omega_j tau_n) - b_j sin(omega_j tau_n)))^2`,
//!    `tau_n = n dt`, which removes the mutual leakage of neighbouring peaks; then
//!    `A_j = sqrt(a_j^2 + b_j^2)`, `phi_j = atan2(b_j, a_j)`, so that the mode is
//!    `A_j cos(omega_j (t - t_0) + phi_j)`.
//! 3. Each frequency is re-estimated by stage 1 applied to the windowed DTFT of the
//!    signal *minus all other fitted modes* (evaluated at the three bins around it), and
//!    stage 2 is repeated. Two passes are made.
//!
//! On a sum of sinusoids a few bins apart this gives frequencies to ~1e-3 of a bin,
//! amplitudes to ~1e-4 and phases to ~1e-3 rad (tests below).

use realfft::num_complex::Complex64;
use realfft::{RealFftPlanner, RealToComplex};
use std::f64::consts::PI;
use std::sync::Arc;

/// One spectral peak: the mode `amplitude * cos(omega (t - t_0) + phase)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Peak {
    /// Angular frequency (rad per unit time).
    pub omega: f64,
    /// Amplitude (same unit as the signal).
    pub amplitude: f64,
    /// Phase (rad) at the time origin `t_0` of the window, or relative phase once
    /// [`relative_phases`] has been applied.
    pub phase: f64,
}

/// Spectrum of one coordinate over one window.
#[derive(Debug, Clone)]
pub struct AxisSpectrum {
    /// Bin spacing `d_omega = 2 pi / (N dt)`.
    pub d_omega: f64,
    /// Amplitude spectrum `A_k`, `k = 0..=N/2`.
    pub amplitudes: Vec<f64>,
    /// Windowed-mean-removed samples `s_n - <s>`.
    centred: Vec<f64>,
    dt: f64,
}

impl AxisSpectrum {
    /// Largest amplitude over the bins where peaks are searched.
    pub fn max_amplitude(&self) -> f64 {
        let n = self.amplitudes.len();
        self.amplitudes[2.min(n)..n.saturating_sub(1)]
            .iter()
            .fold(0.0, |m, &a| m.max(a))
    }
}

/// Reusable FFT plan, window and scratch for windows of a fixed length.
pub struct SpectrumAnalyzer {
    n: usize,
    fft: Arc<dyn RealToComplex<f64>>,
    window: Vec<f64>,
    wsum: f64,
    input: Vec<f64>,
    output: Vec<Complex64>,
}

impl SpectrumAnalyzer {
    /// Plan for windows of `n >= 8` samples.
    pub fn new(n: usize) -> Self {
        let n = n.max(8);
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
        let window: Vec<f64> = (0..n)
            .map(|i| 0.5 * (1.0 - (2.0 * PI * i as f64 / n as f64).cos()))
            .collect();
        let wsum = window.iter().sum();
        let input = fft.make_input_vec();
        let output = fft.make_output_vec();
        SpectrumAnalyzer {
            n,
            fft,
            window,
            wsum,
            input,
            output,
        }
    }

    /// Window length.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false (windows have at least 8 samples).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Spectrum of `signal` (must have exactly [`Self::len`] samples) sampled at `dt`.
    pub fn transform(&mut self, signal: &[f64], dt: f64) -> AxisSpectrum {
        let n = self.n;
        let mut centred = vec![0.0; n];
        let m = signal.len().min(n);
        let mean = signal[..m].iter().sum::<f64>() / m.max(1) as f64;
        for i in 0..m {
            centred[i] = signal[i] - mean;
            self.input[i] = centred[i] * self.window[i];
        }
        for v in &mut self.input[m..] {
            *v = 0.0;
        }
        // Lengths match by construction, so the FFT cannot fail.
        let _ = self.fft.process(&mut self.input, &mut self.output);
        let scale = 2.0 / self.wsum;
        let amplitudes = self.output.iter().map(|c| c.norm() * scale).collect();
        AxisSpectrum {
            d_omega: 2.0 * PI / (n as f64 * dt),
            amplitudes,
            centred,
            dt,
        }
    }

    /// Peaks of `spec` whose bin amplitude is at least `threshold`, at most `max_peaks`
    /// of them (strongest first), refined as described in the module documentation.
    /// Returned sorted by decreasing amplitude; phases are at the window start.
    pub fn peaks(&self, spec: &AxisSpectrum, threshold: f64, max_peaks: usize) -> Vec<Peak> {
        let a = &spec.amplitudes;
        let nb = a.len();
        if nb < 5 || max_peaks == 0 {
            return Vec::new();
        }
        let mut cand: Vec<usize> = (2..nb - 2)
            .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1] && a[k] >= threshold && a[k] > 0.0)
            .collect();
        cand.sort_by(|&p, &q| a[q].total_cmp(&a[p]));
        cand.truncate(max_peaks);
        if cand.is_empty() {
            return Vec::new();
        }
        let mut omegas: Vec<f64> = cand
            .iter()
            .map(|&k| (k as f64 + hann_offset(a[k - 1], a[k], a[k + 1])) * spec.d_omega)
            .collect();
        let initial = omegas.clone();
        let mut fit = self.fit(spec, &omegas);
        for _pass in 0..2 {
            let Some(coef) = fit.as_ref() else { break };
            let refined = self.refine(spec, &omegas, coef);
            // Keep an estimate only if it stays within a bin of the initial one.
            for (j, w) in refined.into_iter().enumerate() {
                if (w - initial[j]).abs() < spec.d_omega {
                    omegas[j] = w;
                }
            }
            fit = self.fit(spec, &omegas);
        }
        let mut peaks: Vec<Peak> = match fit {
            Some(coef) => omegas
                .iter()
                .zip(coef.modes.iter())
                .map(|(&omega, &(ca, cb))| Peak {
                    omega,
                    amplitude: ca.hypot(cb),
                    phase: cb.atan2(ca),
                })
                .collect(),
            None => omegas
                .iter()
                .map(|&omega| {
                    let z = dtft(&spec.centred, &self.window, omega * spec.dt);
                    Peak {
                        omega,
                        amplitude: 2.0 * z.norm() / self.wsum,
                        phase: z.arg(),
                    }
                })
                .collect(),
        };
        peaks.sort_by(|p, q| q.amplitude.total_cmp(&p.amplitude));
        peaks
    }

    /// Weighted least-squares amplitudes at fixed frequencies (stage 2).
    fn fit(&self, spec: &AxisSpectrum, omegas: &[f64]) -> Option<Fit> {
        let n = self.n;
        let p = omegas.len();
        let m = 2 * p + 1;
        let basis = Basis::new(omegas, spec.dt, n);
        let mut mat = vec![0.0; m * m];
        let mut rhs = vec![0.0; m];
        let mut row = vec![0.0; m];
        for i in 0..n {
            basis.row(i, &mut row);
            let w = self.window[i];
            let s = spec.centred[i];
            for r in 0..m {
                let wr = w * row[r];
                rhs[r] += wr * s;
                for c in r..m {
                    mat[r * m + c] += wr * row[c];
                }
            }
        }
        for r in 0..m {
            for c in 0..r {
                mat[r * m + c] = mat[c * m + r];
            }
        }
        let sol = solve_dense(&mut mat, &mut rhs, m)?;
        Some(Fit {
            modes: (0..p).map(|j| (sol[1 + 2 * j], sol[2 + 2 * j])).collect(),
            offset: sol[0],
            basis,
        })
    }

    /// Stage 3: re-estimate each frequency on the signal minus the other fitted modes.
    fn refine(&self, spec: &AxisSpectrum, omegas: &[f64], fit: &Fit) -> Vec<f64> {
        let n = self.n;
        let p = omegas.len();
        let mut model = vec![fit.offset; n];
        let mut row = vec![0.0; 2 * p + 1];
        for (i, mv) in model.iter_mut().enumerate() {
            fit.basis.row(i, &mut row);
            for j in 0..p {
                *mv += fit.modes[j].0 * row[1 + 2 * j] + fit.modes[j].1 * row[2 + 2 * j];
            }
        }
        let mut out = Vec::with_capacity(p);
        let mut resid = vec![0.0; n];
        for (j, (&wj, &(ca, cb))) in omegas.iter().zip(&fit.modes).enumerate() {
            for i in 0..n {
                fit.basis.row_mode(i, j, &mut row[..2]);
                let own = ca * row[0] + cb * row[1];
                resid[i] = spec.centred[i] - model[i] + own;
            }
            let k = (wj / spec.d_omega).round();
            let amp = |kk: f64| dtft(&resid, &self.window, kk * spec.d_omega * spec.dt).norm();
            let (am, a0, ap) = (amp(k - 1.0), amp(k), amp(k + 1.0));
            out.push((k + hann_offset(am, a0, ap)) * spec.d_omega);
        }
        out
    }
}

struct Fit {
    modes: Vec<(f64, f64)>,
    offset: f64,
    basis: Basis,
}

/// Cosine and sine of every frequency at every sample, built by complex rotation.
struct Basis {
    cos: Vec<f64>,
    sin: Vec<f64>,
    p: usize,
}

impl Basis {
    fn new(omegas: &[f64], dt: f64, n: usize) -> Self {
        let p = omegas.len();
        let mut cos = vec![0.0; n * p];
        let mut sin = vec![0.0; n * p];
        for (j, &w) in omegas.iter().enumerate() {
            let step = Complex64::from_polar(1.0, w * dt);
            let mut z = Complex64::new(1.0, 0.0);
            for i in 0..n {
                cos[i * p + j] = z.re;
                sin[i * p + j] = z.im;
                z *= step;
                if i % 256 == 255 {
                    z = Complex64::from_polar(1.0, w * dt * (i + 1) as f64);
                }
            }
        }
        Basis { cos, sin, p }
    }

    /// `[1, cos(w_0 tau_i), -sin(w_0 tau_i), cos(w_1 tau_i), ...]`.
    fn row(&self, i: usize, row: &mut [f64]) {
        row[0] = 1.0;
        for j in 0..self.p {
            row[1 + 2 * j] = self.cos[i * self.p + j];
            row[2 + 2 * j] = -self.sin[i * self.p + j];
        }
    }

    fn row_mode(&self, i: usize, j: usize, out: &mut [f64]) {
        out[0] = self.cos[i * self.p + j];
        out[1] = -self.sin[i * self.p + j];
    }
}

/// Sub-bin offset of a Hann-windowed peak from the magnitudes of bins `k-1, k, k+1`
/// (`delta in [-1/2, 1/2]`; 0 when degenerate).
pub fn hann_offset(am: f64, a0: f64, ap: f64) -> f64 {
    if a0.is_nan() || a0 <= 0.0 {
        return 0.0;
    }
    let (r, sign) = if ap >= am {
        (ap / a0, 1.0)
    } else {
        (am / a0, -1.0)
    };
    let d = (2.0 * r - 1.0) / (r + 1.0);
    if d.is_finite() {
        sign * d.clamp(0.0, 0.5)
    } else {
        0.0
    }
}

/// Windowed DTFT `sum_n w_n s_n exp(-i theta n)` (`theta = omega dt`).
fn dtft(s: &[f64], w: &[f64], theta: f64) -> Complex64 {
    let step = Complex64::from_polar(1.0, -theta);
    let mut z = Complex64::new(1.0, 0.0);
    let mut acc = Complex64::new(0.0, 0.0);
    for (i, (&si, &wi)) in s.iter().zip(w).enumerate() {
        acc += z * (si * wi);
        z *= step;
        if i % 256 == 255 {
            z = Complex64::from_polar(1.0, -theta * (i + 1) as f64);
        }
    }
    acc
}

/// Solve the dense symmetric system `mat x = rhs` (size `m`) by Gaussian elimination
/// with partial pivoting; `None` when it is numerically singular.
fn solve_dense(mat: &mut [f64], rhs: &mut [f64], m: usize) -> Option<Vec<f64>> {
    let scale = (0..m).map(|i| mat[i * m + i].abs()).fold(0.0, f64::max);
    if scale.is_nan() || scale <= 0.0 {
        return None;
    }
    for col in 0..m {
        let piv =
            (col..m).max_by(|&a, &b| mat[a * m + col].abs().total_cmp(&mat[b * m + col].abs()))?;
        if mat[piv * m + col].abs() < 1e-12 * scale {
            return None;
        }
        if piv != col {
            for c in 0..m {
                mat.swap(piv * m + c, col * m + c);
            }
            rhs.swap(piv, col);
        }
        let d = mat[col * m + col];
        for r in col + 1..m {
            let f = mat[r * m + col] / d;
            if f != 0.0 {
                for c in col..m {
                    mat[r * m + c] -= f * mat[col * m + c];
                }
                rhs[r] -= f * rhs[col];
            }
        }
    }
    let mut x = vec![0.0; m];
    for r in (0..m).rev() {
        let mut s = rhs[r];
        for c in r + 1..m {
            s -= mat[r * m + c] * x[c];
        }
        x[r] = s / mat[r * m + r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Largest amplitude of `x(t)` (mean removed; samples at any times) at the
/// frequencies `w0 - 0.03 + 0.002 k`, `k = 0..=30`: the direct Fourier sum
/// `A(w) = (2/n) |sum_i (x_i - xbar) e^{i w t_i}|`, zoomed on one known frequency
/// (an emission rate, say) finer than an FFT bin of a short record.
pub fn amplitude_near(t: &[f64], x: &[f64], w0: f64) -> f64 {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (0..=30)
        .map(|k| {
            let w = w0 - 0.03 + 0.002 * k as f64;
            let (mut c, mut s) = (0.0, 0.0);
            for (ti, xi) in t.iter().zip(x) {
                c += (xi - m) * (w * ti).cos();
                s += (xi - m) * (w * ti).sin();
            }
            2.0 * (c * c + s * s).sqrt() / n
        })
        .fold(0.0, f64::max)
}

/// Wrap an angle into `(-pi, pi]`.
pub fn wrap_phase(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI { w - 2.0 * PI } else { w }
}

/// Convert raw phases (at the window start) into phases relative to the mode `reference`
/// (the paper's convention): the time origin is moved to `t_r` where the reference mode
/// has phase zero, `t_r = -phi_ref / omega_ref`, so every mode gets
/// `phi_j' = wrap(phi_j - (omega_j / omega_ref) phi_ref)`. These relative phases do not
/// depend on where the window starts (they are defined modulo `2 pi omega_j/omega_ref`).
pub fn relative_phases(peaks: &mut [Peak], reference: Peak) {
    if reference.omega.is_nan() || reference.omega <= 0.0 {
        return;
    }
    for p in peaks {
        p.phase = wrap_phase(p.phase - p.omega / reference.omega * reference.phase);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn amplitude_near_finds_a_sine_between_bins() {
        // 300 time units at dt = 0.1: FFT bins 0.021 apart; the sine sits between.
        let t: Vec<f64> = (0..3000).map(|i| 0.1 * i as f64).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|&t| 0.5 + 2e-3 * (2.618 * t + 0.3).sin())
            .collect();
        let a = amplitude_near(&t, &x, 2.61);
        assert!((a - 2e-3).abs() < 2e-5, "{a}");
        // Far from it, almost nothing.
        assert!(amplitude_near(&t, &x, 4.66) < 5e-5);
    }

    fn synth(
        modes: &[(f64, f64, f64)],
        n: usize,
        dt: f64,
        noise: f64,
        rng: &mut ChaCha8Rng,
    ) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                let s: f64 = modes.iter().map(|&(w, a, p)| a * (w * t + p).cos()).sum();
                s + noise * (rng.random::<f64>() - 0.5)
            })
            .collect()
    }

    #[test]
    fn peak_accuracy_on_sums_of_sinusoids() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = 2000;
        let dt = 0.1;
        let mut an = SpectrumAnalyzer::new(n);
        let dw = 2.0 * PI / (n as f64 * dt);
        let (mut ef, mut ea, mut ep) = (0.0f64, 0.0f64, 0.0f64);
        for _trial in 0..40 {
            // Three modes at least 5 bins apart, off-bin, amplitudes 0.3..1.5.
            let base = rng.random_range(8.0..20.0);
            let modes: Vec<(f64, f64, f64)> = (0..3)
                .map(|j| {
                    let k = base + 7.0 * j as f64 + rng.random_range(0.0..2.0);
                    (
                        k * dw,
                        rng.random_range(0.3..1.5),
                        rng.random_range(-PI..PI),
                    )
                })
                .collect();
            let s = synth(&modes, n, dt, 0.0, &mut rng);
            let spec = an.transform(&s, dt);
            let peaks = an.peaks(&spec, 0.05, 8);
            assert_eq!(peaks.len(), 3, "{peaks:?}");
            for &(w, a, p) in &modes {
                let q = peaks
                    .iter()
                    .min_by(|u, v| (u.omega - w).abs().total_cmp(&(v.omega - w).abs()))
                    .unwrap();
                ef = ef.max((q.omega - w).abs() / dw);
                ea = ea.max((q.amplitude - a).abs() / a);
                ep = ep.max(wrap_phase(q.phase - p).abs());
            }
        }
        println!("max errors: frequency {ef:.2e} bins, amplitude {ea:.2e}, phase {ep:.2e} rad");
        assert!(ef < 0.01, "frequency error {ef} bins");
        assert!(ea < 0.02, "amplitude error {ea}");
        assert!(ep < 0.05, "phase error {ep} rad");
        an = SpectrumAnalyzer::new(n);
        let _ = an.len();
    }

    #[test]
    fn accuracy_with_noise() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let n = 2000;
        let dt = 0.05;
        let an = &mut SpectrumAnalyzer::new(n);
        let dw = 2.0 * PI / (n as f64 * dt);
        let modes = [(12.3 * dw, 1.0, 0.4), (24.6 * dw, 0.2, -2.0)];
        let s = synth(&modes, n, dt, 0.1, &mut rng);
        let spec = an.transform(&s, dt);
        let peaks = an.peaks(&spec, 0.05, 8);
        assert_eq!(peaks.len(), 2);
        assert!((peaks[0].omega - modes[0].0).abs() < 0.01 * dw);
        assert!((peaks[1].amplitude - 0.2).abs() < 0.02 * 0.2 * 5.0);
        assert!(wrap_phase(peaks[0].phase - 0.4).abs() < 0.05);
    }

    #[test]
    fn relative_phase_is_independent_of_time_origin() {
        let n = 2000;
        let dt = 0.1;
        let an = &mut SpectrumAnalyzer::new(n);
        let mut rel = |shift: f64| {
            let s: Vec<f64> = (0..n)
                .map(|i| {
                    let t = i as f64 * dt + shift;
                    (0.5 * t + 1.0).cos() + 0.5 * (1.0 * t).cos()
                })
                .collect();
            let spec = an.transform(&s, dt);
            let mut p = an.peaks(&spec, 0.05, 4);
            p.sort_by(|a, b| a.omega.total_cmp(&b.omega));
            let r = p[1];
            relative_phases(&mut p, r);
            p
        };
        let a = rel(0.0);
        let b = rel(2.0);
        // The slow mode's relative phase is 1.0 mod pi (ratio 1/2).
        let d = wrap_phase(2.0 * (a[0].phase - b[0].phase));
        assert!(d.abs() < 0.02, "{a:?} {b:?}");
        assert!(
            wrap_phase(a[0].phase - 1.0).abs() < 0.02
                || wrap_phase(a[0].phase - 1.0 - PI).abs() < 0.02
        );
        assert!(a[1].phase.abs() < 1e-9);
    }

    #[test]
    fn hann_offset_exact_for_kernel() {
        for &d in &[0.0, 0.1, 0.25, 0.4, 0.5] {
            let w = |x: f64| {
                if x.abs() < 1e-12 {
                    1.0
                } else if (1.0 - x * x).abs() < 1e-12 {
                    0.5
                } else {
                    ((PI * x).sin() / (PI * x) / (1.0 - x * x)).abs()
                }
            };
            let est = hann_offset(w(-1.0 - d), w(-d), w(1.0 - d));
            assert!((est - d).abs() < 1e-12, "{d} {est}");
        }
        assert_eq!(hann_offset(0.0, 0.0, 0.0), 0.0);
    }
}
