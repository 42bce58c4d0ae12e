//! Seeded confusion test of the pattern classifier on perturbed kinematic presets.
//! Run with `cargo test --release --test analysis_confusion -- --nocapture`
//! to see the confusion matrices.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
mod common;
use std::f64::consts::PI;
use stitch::analysis::coiling::OmegaC;
use stitch::analysis::kinematic::{Mode, ModeSet, PRESETS, default_dt, gaussian};
use stitch::analysis::report::{OmegaCInfo, analyze};
use stitch::analysis::{AnalysisParams, ContactRecord, Label};

const DRAWS: usize = 200;
const WINDOW: usize = 2000;

fn info() -> OmegaCInfo {
    OmegaCInfo {
        source: "constant".into(),
        value: None,
        file: None,
        branches: vec![],
    }
}

/// Label of the single window of `rec`.
fn label_of(rec: &ContactRecord, omega_c: f64) -> Label {
    let params = AnalysisParams::default();
    let (a, _) = analyze(rec, &params, &OmegaC::Constant(omega_c), info(), "test").unwrap();
    assert_eq!(a.windows.len(), 1);
    a.windows[0].label
}

/// One perturbed draw of a preset: random overall phase (time offset), distinct
/// frequencies jittered by up to 2 %, amplitudes by up to 20 %, Gaussian noise of 5 % of
/// the largest amplitude, Omega_c in [0.5, 2.5], belt speed in [0, 1.5].
///
/// Side kicks are planar and fold: their transverse motion is noise of 1e-4 of the
/// largest amplitude (the model's planar folding has std(y) 1e-7–1e-4 of std(x)), and
/// the belt speed is drawn in [0, 0.8] times the fundamental's speed `a_1 omega_1`.
fn draw_preset(name: &str, rng: &mut ChaCha8Rng, k: Knobs) -> (ContactRecord, f64) {
    let p = stitch::analysis::preset(name).unwrap();
    let omega_c = rng.random_range(0.5..2.5);
    let mut v = rng.random_range(0.0..1.5);
    let dt = k.dt.unwrap_or_else(|| default_dt(omega_c));
    let ms = p.modes(omega_c).jittered(rng, k.freq, k.amp);
    let t_offset = rng.random_range(0.0..12.0 * PI / omega_c);
    let noise = if ms.max_amplitude() > 0.0 {
        k.noise * ms.max_amplitude()
    } else {
        1e-6
    };
    let h = rng.random_range(0.5..2.0);
    if name == "side_kicks" {
        v = rng.random_range(0.0..0.8) * ms.x[0].amplitude * ms.x[0].omega;
    }
    let mut rec = ms.record(WINDOW, dt, t_offset, h, v, noise, rng);
    if name == "side_kicks" {
        let a = ms.max_amplitude();
        rec.y.iter_mut().for_each(|y| *y = 1e-4 * a * gaussian(rng));
    }
    (rec, omega_c)
}

/// The side-kicks preset made not to fold (the belt faster than 1.5-3 times the
/// largest speed of the contact point) or not planar (transverse noise as large as
/// the longitudinal, `planar_noise`): a wavy line or a noisy record, not side kicks.
fn draw_planar_not_side_kicks(rng: &mut ChaCha8Rng, planar_noise: bool) -> (ContactRecord, f64) {
    let (mut rec, oc) = draw_preset("side_kicks", rng, SPEC);
    if planar_noise {
        let a = rec.x.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        rec.y.iter_mut().for_each(|y| *y = 0.05 * a * gaussian(rng));
    } else {
        let dt = rec.t[1] - rec.t[0];
        let speed = rec
            .x
            .windows(2)
            .map(|w| (w[1] - w[0]) / dt)
            .fold(0.0f64, f64::max);
        let v = rng.random_range(1.5..3.0) * speed;
        rec.v.iter_mut().for_each(|x| *x = v);
    }
    (rec, oc)
}

/// Six incommensurate modes per axis, comparable amplitudes drifting slowly.
fn draw_disorder(rng: &mut ChaCha8Rng) -> (ContactRecord, f64) {
    let omega_c = rng.random_range(0.5..2.5);
    let dt = default_dt(omega_c);
    let t_win = WINDOW as f64 * dt;
    let d_omega = 2.0 * PI / t_win;
    let mut axis = || {
        let mut modes: Vec<(Mode, f64, f64)> = Vec::new();
        while modes.len() < 6 {
            let w = omega_c * rng.random_range(0.25..3.0);
            if modes
                .iter()
                .any(|(m, _, _)| (m.omega - w).abs() < (0.06 * w).max(5.0 * d_omega))
            {
                continue;
            }
            let mode = Mode {
                omega: w,
                amplitude: rng.random_range(0.6..1.0),
                phase: rng.random_range(-PI..PI),
            };
            let eps = 2.0 * PI / t_win * rng.random_range(0.3..1.0);
            modes.push((mode, eps, rng.random_range(-PI..PI)));
        }
        modes
    };
    let (mx, my) = (axis(), axis());
    let s = |ms: &[(Mode, f64, f64)], t: f64| {
        ms.iter()
            .map(|(m, e, th)| {
                m.amplitude * (1.0 + 0.3 * (e * t + th).sin()) * (m.omega * t + m.phase).cos()
            })
            .sum::<f64>()
    };
    let mut rec = ContactRecord::default();
    for i in 0..WINDOW {
        let t = i as f64 * dt;
        let x = s(&mx, t) + 0.05 * gaussian(rng);
        let y = s(&my, t) + 0.05 * gaussian(rng);
        rec.push(t, x, y, 1.0, 0.5);
    }
    (rec, omega_c)
}

/// Perturbation sizes: frequency jitter, amplitude jitter, noise (fraction of the
/// largest amplitude).
#[derive(Clone, Copy)]
struct Knobs {
    freq: f64,
    amp: f64,
    noise: f64,
    /// Fixed sampling step instead of `default_dt(Omega_c)`.
    dt: Option<f64>,
}

/// The specified perturbations: 2 % frequency, 20 % amplitude jitter, 5 % noise.
const SPEC: Knobs = Knobs {
    freq: 0.02,
    amp: 0.2,
    noise: 0.05,
    dt: None,
};

/// Correct labels of `row` (a pattern's counts over `Label::ALL`) out of `DRAWS`.
fn correct(name: &str, row: &[usize]) -> usize {
    let truth = Label::from_name(name).unwrap();
    row[Label::ALL.iter().position(|&q| q == truth).unwrap()]
}

/// Draws of `name` labelled `label`.
fn count(rows: &[(String, Vec<usize>)], name: &str, label: Label) -> usize {
    let row = &rows.iter().find(|(n, _)| n == name).unwrap().1;
    row[Label::ALL.iter().position(|&q| q == label).unwrap()]
}

/// The specified perturbations: required >= 95 % per preset, >= 90 % for disorder.
/// MEASURED: every draw of every pattern right (200/200); guarded at 98 %.
#[test]
fn confusion_matrix() {
    let rows = confusion(SPEC, 20240604);
    for (name, row) in &rows {
        common::between(
            &format!("confusion, {name}: fraction right"),
            correct(name, row) as f64 / DRAWS as f64,
            0.98,
            1.0,
        );
    }
}

/// Margins: twice the specified perturbations (4 % frequency, 40 % amplitude jitter,
/// 10 % noise). MEASURED: 88–94 % of each preset right (translated coiling, side
/// kicks, catenary and disorder 100 %), the misses going to `unclassified` except between double meanders and
/// the W pattern (14 and 10 of 200), whose amplitude ranges then overlap. Asserted:
/// at least 85 % right, no other confusion, at most 10 % between those two.
#[test]
fn confusion_matrix_doubled_perturbations() {
    let rows = confusion(
        Knobs {
            freq: 0.04,
            amp: 0.4,
            noise: 0.10,
            dt: None,
        },
        99,
    );
    for (name, row) in &rows {
        common::between(
            &format!("doubled perturbations, {name}: fraction right"),
            correct(name, row) as f64 / DRAWS as f64,
            0.85,
            1.0,
        );
        let truth = Label::from_name(name).unwrap();
        for (k, &c) in row.iter().enumerate() {
            let l = Label::ALL[k];
            let allowed = l == truth
                || l == Label::Unclassified
                || matches!(
                    (truth, l),
                    (Label::DoubleMeanders, Label::WPattern)
                        | (Label::WPattern, Label::DoubleMeanders)
                );
            assert!(allowed || c == 0, "{name} labelled {l:?} {c} times");
        }
    }
    for (a, b) in [
        ("double_meanders", Label::WPattern),
        ("w_pattern", Label::DoubleMeanders),
    ] {
        common::within(
            &format!("doubled perturbations: {a} labelled {b:?} (fraction)"),
            count(&rows, a, b) as f64 / DRAWS as f64,
            0.10,
        );
    }
}

/// The paper's fixed step `dt = 0.1` for every `Omega_c` in [0.5, 2.5] (a window
/// then spans only ~5 periods of `Omega_c/3` when `Omega_c = 0.5`). MEASURED: every
/// draw right; guarded at 98 %.
#[test]
fn confusion_matrix_paper_step() {
    let rows = confusion(
        Knobs {
            dt: Some(0.1),
            ..SPEC
        },
        7,
    );
    for (name, row) in &rows {
        common::between(
            &format!("paper step, {name}: fraction right"),
            correct(name, row) as f64 / DRAWS as f64,
            0.98,
            1.0,
        );
    }
}

/// Print the confusion matrix of `DRAWS` draws per pattern (rows: truth, columns:
/// labels in the order of `Label::ALL`) and return it.
fn confusion(k: Knobs, seed: u64) -> Vec<(String, Vec<usize>)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut rows: Vec<(String, Vec<usize>)> = Vec::new();
    let names: Vec<&str> = PRESETS.iter().map(|p| p.name).chain(["disorder"]).collect();
    for name in &names {
        let mut counts = vec![0usize; Label::ALL.len()];
        for _ in 0..DRAWS {
            let (rec, oc) = if *name == "disorder" {
                draw_disorder(&mut rng)
            } else {
                draw_preset(name, &mut rng, k)
            };
            let l = label_of(&rec, oc);
            counts[Label::ALL.iter().position(|&q| q == l).unwrap()] += 1;
        }
        rows.push((name.to_string(), counts));
    }
    let abbrev = [
        "TC", "M", "AL", "DC", "DM", "SC", "W", "SK", "Cat", "Dis", "Unc",
    ];
    let mut out = format!(
        "confusion matrix: {DRAWS} draws per pattern; frequency jitter {}, amplitude jitter {}, noise {}, dt {:?}\n",
        k.freq, k.amp, k.noise, k.dt
    );
    out += &format!("{:<20}", "truth \\ label");
    for a in abbrev {
        out += &format!("{a:>5}");
    }
    for (name, counts) in &rows {
        out += &format!("\n{name:<20}");
        for c in counts {
            out += &format!("{c:>5}");
        }
    }
    eprintln!("{out}");
    rows
}

/// The side-kicks preset without folding (a faster belt) or with transverse noise
/// (5 % of the largest amplitude) is never side kicks. MEASURED: 200 of 200
/// unclassified each.
#[test]
fn planar_without_folding_or_transverse_noise_is_not_side_kicks() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    for noisy in [false, true] {
        let mut n = 0;
        for _ in 0..DRAWS {
            let (rec, oc) = draw_planar_not_side_kicks(&mut rng, noisy);
            if label_of(&rec, oc) == Label::SideKicks {
                n += 1;
            }
        }
        assert_eq!(n, 0, "transverse noise {noisy}: {n} of {DRAWS} side kicks");
    }
}

#[test]
fn white_noise_alone_has_an_empty_spectrum() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for _ in 0..20 {
        let oc = rng.random_range(0.5..2.5);
        let rec = ModeSet::default().record(WINDOW, default_dt(oc), 0.0, 1.0, 1.0, 0.1, &mut rng);
        assert_eq!(label_of(&rec, oc), Label::Catenary);
    }
}

#[test]
fn contact_at_rest_is_catenary() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..20 {
        let oc = rng.random_range(0.5..2.5);
        let ms = ModeSet::default();
        let mut rec = ms.record(WINDOW, default_dt(oc), 0.0, 1.0, 1.0, 1e-6, &mut rng);
        let (x0, y0) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        rec.x.iter_mut().for_each(|x| *x += x0);
        rec.y.iter_mut().for_each(|y| *y += y0);
        assert_eq!(label_of(&rec, oc), Label::Catenary);
    }
}

/// Translated coiling whose loop is not a circle: the preset (specified perturbations)
/// with a third harmonic on x and y, each of a random amplitude in `amp` times the
/// fundamental's and a random phase (the model's coils at H^ ~ 1.6 and the slowest
/// belts show 0.17-0.19). Labels of `DRAWS` draws.
fn coils_with_a_third_harmonic(amp: (f64, f64), seed: u64) -> Vec<Label> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..DRAWS)
        .map(|_| {
            let p = stitch::analysis::preset("translated_coiling").unwrap();
            let omega_c = rng.random_range(0.5..2.5);
            let mut ms = p.modes(omega_c).jittered(&mut rng, SPEC.freq, SPEC.amp);
            let (wx, wy) = (ms.x[0], ms.y[0]);
            for (axis, f) in [(&mut ms.x, wx), (&mut ms.y, wy)] {
                axis.push(Mode {
                    omega: 3.0 * f.omega,
                    amplitude: rng.random_range(amp.0..amp.1) * f.amplitude,
                    phase: rng.random_range(-PI..PI),
                });
            }
            let t_offset = rng.random_range(0.0..12.0 * PI / omega_c);
            let noise = SPEC.noise * ms.max_amplitude();
            let v = rng.random_range(0.0..1.5);
            let rec = ms.record(
                WINDOW,
                default_dt(omega_c),
                t_offset,
                1.0,
                v,
                noise,
                &mut rng,
            );
            label_of(&rec, omega_c)
        })
        .collect()
}

/// A third harmonic of up to 0.25 of the fundamental keeps a coil a coil; one of
/// 0.4-0.6 (beyond the signature's 0.3) is no longer translated coiling.
/// MEASURED: 200 of 200 translated coiling (without the signature's harmonic 3, 9
/// of 200); 0 of 200.
#[test]
fn translated_coiling_with_a_third_harmonic() {
    let with = coils_with_a_third_harmonic((0.1, 0.25), 41);
    let n = with
        .iter()
        .filter(|&&l| l == Label::TranslatedCoiling)
        .count();
    common::between(
        "third harmonic 0.1-0.25: fraction translated coiling",
        n as f64 / DRAWS as f64,
        0.98,
        1.0,
    );
    let strong = coils_with_a_third_harmonic((0.4, 0.6), 43);
    let n = strong
        .iter()
        .filter(|&&l| l == Label::TranslatedCoiling)
        .count();
    assert_eq!(
        n, 0,
        "third harmonic 0.4-0.6: {n} of {DRAWS} translated coiling"
    );
}

/// Side kicks whose fold frequency jumps within the window, as the model's do under a
/// ramp (at H^ = 1.72-1.79, V^ = 0.1 from 2.25 to 2.72 over a few windows): the
/// preset's fold at `omega_1` up to a random time `t_s` (0.3-0.7 of the window), then
/// at `(1 + c) omega_1`, `|c|` in `jump`, its phase continuous; or, with `doubled`, the
/// fixed fold with a period doubling (a term at `omega_1 / 2` of 0.2-0.4 of the
/// fundamental). Sampled as the model is, `dt = 0.1` with `Omega^_c` in [3.5, 4.5]
/// (the fold at ~2.4, 75 periods a window: a jump of 4 % is 3 bins). Planar
/// (transverse noise 1e-4), folding (belt speed 0-0.8 times the fundamental's
/// speed). Labels of `DRAWS` draws.
fn jumping_folds(jump: (f64, f64), doubled: bool, seed: u64) -> Vec<Label> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..DRAWS)
        .map(|_| {
            let p = stitch::analysis::preset("side_kicks").unwrap();
            let omega_c = rng.random_range(3.5..4.5);
            let ms = p.modes(omega_c).jittered(&mut rng, SPEC.freq, SPEC.amp);
            let w1 = ms.x[0].omega;
            let dt = 0.1;
            let t_s = rng.random_range(0.3..0.7) * WINDOW as f64 * dt;
            let c = if doubled {
                0.0
            } else {
                rng.random_range(jump.0..jump.1) * if rng.random::<bool>() { 1.0 } else { -1.0 }
            };
            let sub = rng.random_range(0.2..0.4) * ms.x[0].amplitude;
            let sub_phase = rng.random_range(-PI..PI);
            let t0 = rng.random_range(0.0..12.0 * PI / omega_c);
            let a = ms.max_amplitude();
            let v = rng.random_range(0.0..0.8) * ms.x[0].amplitude * w1;
            let mut rec = ContactRecord::default();
            for i in 0..WINDOW {
                let t = i as f64 * dt;
                let phase = w1 * (t0 + t.min(t_s) + (1.0 + c) * (t - t_s).max(0.0));
                let mut x: f64 =
                    ms.x.iter()
                        .map(|q| q.amplitude * ((q.omega / w1) * phase + q.phase).cos())
                        .sum();
                if doubled {
                    x += sub * (0.5 * phase + sub_phase).cos();
                }
                x += SPEC.noise * a * gaussian(&mut rng);
                rec.push(t, x, 1e-4 * a * gaussian(&mut rng), 1.0, v);
            }
            label_of(&rec, omega_c)
        })
        .collect()
}

/// A fold whose frequency jumps by 4-10 % within the window is side kicks (its
/// lines split into neighbouring peaks within the signature's spread); a doubled
/// fold is not. MEASURED: 188 of 200 side kicks (184 before the fold's speed was rebuilt from all its split lines over the window), the others unclassified (without
/// the spread, 81 of 200); 0 of 200 doubled folds. Asserted: at least 88 %, nothing
/// but side kicks or unclassified.
#[test]
fn side_kicks_whose_frequency_jumps() {
    let jumping = jumping_folds((0.04, 0.10), false, 47);
    let n = jumping.iter().filter(|&&l| l == Label::SideKicks).count();
    common::between(
        "fold jumping by 4-10 %: fraction side kicks",
        n as f64 / DRAWS as f64,
        0.88,
        1.0,
    );
    assert!(
        jumping
            .iter()
            .all(|&l| l == Label::SideKicks || l == Label::Unclassified)
    );
    let doubled = jumping_folds((0.0, 0.0), true, 53);
    let n = doubled.iter().filter(|&&l| l == Label::SideKicks).count();
    assert_eq!(n, 0, "doubled fold: {n} of {DRAWS} side kicks");
}

/// Label of the single window of `rec` with the thread's radius `a` at the contact
/// point known (a coiling curve at `Omega_c` with `a1 = a`).
fn label_with_radius(rec: &ContactRecord, omega_c: f64, a: f64) -> Label {
    let csv = format!("h,omega,a1\n0.1,{omega_c},{a}\n10,{omega_c},{a}\n");
    let c = stitch::analysis::coiling::CoilingCurve::from_reader(csv.as_bytes(), "c").unwrap();
    let params = AnalysisParams::default();
    let (r, _) = analyze(rec, &params, &OmegaC::Curve(c), info(), "test").unwrap();
    assert_eq!(r.windows.len(), 1);
    r.windows[0].label
}

/// The side-kicks preset (specified perturbations, folding) with transverse motion
/// well above `planar_transverse`: a line at the fold's frequency of 1-3 % of the
/// fold (a flattened loop, below the peak threshold) and noise of 1-3 %. With the
/// thread's radius at the contact point known, it is side kicks when the transverse
/// amplitude `sqrt(2) std(y)` is 0.3-0.9 of the radius (the laid thread strays by
/// less than its width) and never when it is 1.2-3 times the radius. Labels of
/// `DRAWS` draws for a ratio range.
fn folds_with_transverse_motion(ratio: (f64, f64), seed: u64) -> Vec<Label> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..DRAWS)
        .map(|_| {
            let (mut rec, oc) = draw_preset("side_kicks", &mut rng, SPEC);
            let a = rec.x.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let (line, noise) = (rng.random_range(0.01..0.03), rng.random_range(0.01..0.03));
            let w1 = 0.6 * oc;
            let phase = rng.random_range(-PI..PI);
            for (y, t) in rec.y.iter_mut().zip(&rec.t) {
                *y = a * (line * (w1 * t + phase).cos() + noise * gaussian(&mut rng));
            }
            let std_y = stitch::analysis::report::detrended_std(&rec.y);
            let radius = std::f64::consts::SQRT_2 * std_y / rng.random_range(ratio.0..ratio.1);
            label_with_radius(&rec, oc, radius)
        })
        .collect()
}

/// MEASURED: 200 of 200 side kicks within the radius, 0 of 200 beyond it (and
/// 0 of 200 without a radius: the test above).
#[test]
fn folds_straying_less_than_the_thread_radius_are_side_kicks() {
    let within = folds_with_transverse_motion((0.3, 0.9), 61);
    let n = within.iter().filter(|&&l| l == Label::SideKicks).count();
    eprintln!("within the radius: {n} of {DRAWS} side kicks");
    common::between(
        "transverse amplitude 0.3-0.9 of the radius: fraction side kicks",
        n as f64 / DRAWS as f64,
        0.98,
        1.0,
    );
    let beyond = folds_with_transverse_motion((1.2, 3.0), 67);
    let n = beyond.iter().filter(|&&l| l == Label::SideKicks).count();
    assert_eq!(
        n, 0,
        "transverse amplitude 1.2-3 radii: {n} of {DRAWS} side kicks"
    );
}

/// Translated coiling whose loop is an ellipse: the preset (specified perturbations)
/// with the amplitude of one axis (x or y at random) scaled by a factor drawn in
/// `minor`. Labels of `DRAWS` draws.
fn elliptic_coils(minor: (f64, f64), seed: u64) -> Vec<Label> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..DRAWS)
        .map(|_| {
            let p = stitch::analysis::preset("translated_coiling").unwrap();
            let omega_c = rng.random_range(0.5..2.5);
            let mut ms = p.modes(omega_c).jittered(&mut rng, SPEC.freq, SPEC.amp);
            let f = rng.random_range(minor.0..minor.1);
            if rng.random::<bool>() {
                ms.x[0].amplitude *= f;
            } else {
                ms.y[0].amplitude *= f;
            }
            let t_offset = rng.random_range(0.0..12.0 * PI / omega_c);
            let noise = SPEC.noise * ms.max_amplitude();
            let v = rng.random_range(0.0..1.5);
            let rec = ms.record(
                WINDOW,
                default_dt(omega_c),
                t_offset,
                1.0,
                v,
                noise,
                &mut rng,
            );
            label_of(&rec, omega_c)
        })
        .collect()
}

/// An elliptic coil (axes 1 : 0.2-0.5, the model's coils at H^ = 1.5-1.65 and the
/// slowest belts have 0.15-0.5) is translated coiling; one flattened to 1 : 0.03-0.08
/// (its minor line below `extra_max` after the amplitude jitter) is not.
/// MEASURED: 200 of 200; 0 of 200.
#[test]
fn elliptic_coils_are_translated_coiling() {
    let open = elliptic_coils((0.2, 0.5), 71);
    let n = open
        .iter()
        .filter(|&&l| l == Label::TranslatedCoiling)
        .count();
    eprintln!("elliptic coils 1 : 0.2-0.5: {n} of {DRAWS} translated coiling");
    common::between(
        "elliptic coils 1 : 0.2-0.5: fraction translated coiling",
        n as f64 / DRAWS as f64,
        0.98,
        1.0,
    );
    let flat = elliptic_coils((0.03, 0.08), 73);
    let n = flat
        .iter()
        .filter(|&&l| l == Label::TranslatedCoiling)
        .count();
    assert_eq!(
        n, 0,
        "flattened coils 1 : 0.03-0.08: {n} of {DRAWS} translated coiling"
    );
}
