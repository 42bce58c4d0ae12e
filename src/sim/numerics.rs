//! The numerical parameters of a run: one struct, [`Numerics`], read from a
//! scenario's `[numerics]` table as it is and stored in the [`super::Simulation`]
//! (and its checkpoints) with its derived defaults resolved
//! ([`Numerics::resolve`]). Each field's default is written in its doc; the library
//! and the scenario files share them ([`Numerics::default`]).
//!
//! A table may name a [`Preset`] (`preset = "paper"`): the preset gives every field,
//! and each field written in the same table overrides the preset's value
//! ([`Numerics::from_table`]; docs/validation.md, The paper preset).

use crate::adapt::RefineProfile;
use crate::bc::Nozzle;
use crate::error::{Result, StitchError, require_non_negative, require_positive};
use crate::model::{CapillaryArea, CapillaryMode, Model, Twist};
use serde::{Deserialize, Deserializer, Serialize};
use std::fmt;
use std::str::FromStr;

/// A named set of numerical choices, the starting point of a `[numerics]` table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// The converged defaults ([`Numerics::default`]).
    #[default]
    Default,
    /// The seed paper's numerics as far as it describes them: implicit Euler at
    /// h = 0.1, emission length 0.005 (0.86/172) with the inflow edge split in two
    /// equal halves, greedy roll-back with step halvings and no sub-steps, a nominal
    /// length of twice the emission length high up falling exponentially to 0.005 at
    /// the belt, no coarsening ([`Numerics::paper`]; each choice and the sentence of
    /// the seed it comes from: docs/validation.md, The paper preset).
    Paper,
}

impl Preset {
    /// Every preset's name, as written in files and on the command line.
    pub const NAMES: [&'static str; 2] = ["default", "paper"];

    /// The numerics this preset gives (its `preset` field set to it).
    pub fn numerics(self) -> Numerics {
        match self {
            Preset::Default => Numerics::default(),
            Preset::Paper => Numerics::paper(),
        }
    }

    /// The preset's name.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Default => "default",
            Preset::Paper => "paper",
        }
    }
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Preset {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "default" => Ok(Preset::Default),
            "paper" => Ok(Preset::Paper),
            _ => Err(format!(
                "unknown numerics preset `{s}` (the presets are {})",
                Preset::NAMES.join(", ")
            )),
        }
    }
}

/// How vertices are captured by the belt.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Landing {
    /// Roll-back with unilateral contact: the first solve already captures the
    /// lowest vertex whose velocity at the start of the step takes it below the belt;
    /// a capture whose constraint force pulls the vertex down (it would not have
    /// reached the belt) is released, and a free vertex that ends below the belt is
    /// captured, the step being discarded and redone until both hold: the captured
    /// vertices are those the belt must push up, the complementarity solution of
    /// the linearised step up to one rule: a vertex is released at most once per
    /// (sub-)step and kept if captured again, so that the loop ends (allowing any
    /// number of releases changes Omega at H^ = 0.86 by 1e-5). With `capture = "stop"` no capture is predicted or released
    /// ([`Landing::RollBackGreedy`]). Written `active_set` before 0.2.
    #[serde(alias = "active_set")]
    RollBack,
    /// Greedy roll-back (the default before 0.2): every vertex the trial solve sends
    /// below the belt is captured and kept, including those that the capture of a
    /// lower vertex would have held above it; they land in bursts.
    RollBackGreedy,
    /// Project penetrating vertices onto the belt after the step (their velocity
    /// set to the belt's). With implicit Euler this is the naive method whose landing
    /// accelerations overshoot 3x at h = 0.1; with BDF2 and sub-steps from the
    /// landing rate its peaks are those of the converged landing (docs/model.md,
    /// Belt; docs/validation.md, Time stepping and landing).
    #[default]
    Project,
}

/// What the running landing rate that sets the sub-steps counts
/// ([`Numerics::substep_rate`]; docs/model.md, Time step).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SubstepRate {
    /// Vertices captured per unit time.
    #[default]
    Captures,
    /// Thread length laid on the belt per unit time (each edge counted when its
    /// second end lands) over the nominal edge length at the belt, `l_near`.
    LandedLength,
}

impl SubstepRate {
    fn is_captures(&self) -> bool {
        *self == SubstepRate::Captures
    }
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// How a vertex caught by roll-back is constrained in the redone step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Capture {
    /// Vertical velocity `-z/h`: the vertex arrives exactly on the belt at the end of
    /// the step (its horizontal velocity free), and moves with the belt afterwards.
    #[default]
    Exact,
    /// Full belt velocity during the step (the impact acts within the step); the
    /// vertex is put on the belt at the end of it (a height correction below the
    /// rejected trial's `h |u_z|`).
    Stop,
    /// At its own crossing time: the vertex flies on the path of the solve in which
    /// it was free (the start-of-step velocity for a predicted landing) down to the
    /// belt, at the fraction `theta` of the step where that path crosses it, and moves
    /// with the belt for the rest of the step. Its velocity is prescribed to the
    /// mean that puts it at that end point, so that the landing point is second-order
    /// accurate in `h` (docs/model.md, Belt).
    Crossing,
}

/// The time-stepping scheme (docs/model.md, Time step).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// Linearised implicit Euler (first order), the paper's scheme and the only
    /// one before 0.3.
    Euler,
    /// Linearised variable-step BDF2 (second order): the viscous matrix and the
    /// forces at positions extrapolated to the end of the step, one step of
    /// implicit Euler for a vertex without a past (the start, emitted vertices).
    #[default]
    Bdf2,
}

/// Most successive halvings of one step [`Numerics::max_halvings`] accepts
/// (2^20 sub-steps).
pub const MAX_HALVINGS: u32 = 20;

/// Default twisting modulus factor of [`Twist::Reduced`].
pub const DEFAULT_TWIST_FACTOR: f64 = 1e-3;

/// Default spin regulariser of [`Twist::Free`].
pub const DEFAULT_SPIN_PENALTY: f64 = 1e-3;

/// Numerical parameters of a run: the `[numerics]` table of a scenario.
///
/// On a restart from a checkpoint (`setup.checkpoint`) the scenario's `[numerics]`
/// replace the checkpoint's, defaults included: a run can be continued with another
/// time step, landing method or mesh (copy the first run's table to continue it
/// unchanged). Only `emission_length`, the nozzle's geometry, must stay the
/// checkpoint's (docs/model.md, Checkpoints).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    /// The preset the other fields start from (default `default`: the values written
    /// in these docs; `paper`: [`Numerics::paper`]). A field written in the same
    /// table overrides the preset's value.
    pub preset: Preset,
    /// Time step `h` (default 0.1; with `bdf2` keep h <= 0.1: at h = 0.2 the thread
    /// at H^ = 0.86 does not coil).
    pub h: f64,
    /// Time-stepping scheme (default `bdf2`; `euler` is the paper's and 0.2's).
    pub scheme: Scheme,
    /// Emission length `l_e`: each emitted edge starts this long (default 0.0025,
    /// half the paper's 0.86/172: the converged value).
    pub emission_length: f64,
    /// Inflow edge length after an emission, in units of `l_e` (default 3, at most
    /// 8; see [`crate::bc::Nozzle`]). 3 makes the inflow edge vary between 3 and 4
    /// `l_e` (not 1 and 2), which removes a slow modulation of the lower coiling branch
    /// at H^ = 1.3 and shrinks the emission-frequency ripple of a dragged thread.
    pub top_fraction: f64,
    /// Capture method (default `project`; 0.2's was `roll_back`).
    pub landing: Landing,
    /// How roll-back constrains a captured vertex (default `exact`; roll-back only).
    pub capture: Capture,
    /// Most vertices captured in one (sub)step before the step is halved (default 3;
    /// roll-back only).
    pub max_captures: usize,
    /// Most successive halvings of one step (default 5, at most [`MAX_HALVINGS`];
    /// roll-back only).
    pub max_halvings: u32,
    /// Sub-steps per step: as many equal sub-steps as keep the belt's landing rate
    /// (a running mean of the captures) at most this many vertices per sub-step
    /// (default 3; 0: the step is not divided, but for roll-back halvings).
    pub landings_per_substep: f64,
    /// What the landing rate of `landings_per_substep` counts (default `captures`:
    /// the vertices landed per unit time; `landed_length`: the thread length laid on
    /// the belt per unit time in nominal belt edges, `l_near`, which does not depend
    /// on the sub-steps taken; docs/model.md, Time step).
    #[serde(skip_serializing_if = "SubstepRate::is_captures")]
    pub substep_rate: SubstepRate,
    /// Hysteresis of the sub-step count (default 0: none; below 1): the count rises
    /// as soon as the landing rate needs it, and falls from `m` to `m' < m` only
    /// when the rate needs at most `m' (1 - substep_margin)` sub-steps.
    #[serde(skip_serializing_if = "is_zero")]
    pub substep_margin: f64,
    /// Most sub-steps per step from the landing rate (default 16).
    pub max_substeps: u32,
    /// Nominal edge length far from the belt (default 0: twice the emission length,
    /// 0.005 with the default `l_e`); see [`RefineProfile`].
    pub l_far: f64,
    /// Nominal edge length at the belt (default 0.005). With the defaults it equals
    /// `l_far`: the nominal length is uniform.
    pub l_near: f64,
    /// E-folding height of the change from `l_near` to `l_far` (default 0.1); refused
    /// when `l_far` (resolved) equals `l_near`, where it has no effect.
    pub decay: f64,
    /// Edges shorter than this fraction of their nominal length are merged with a
    /// neighbour (default [`crate::adapt::MERGE_FRACTION`], 0.25; 0 disables
    /// coarsening; must be below 1/2, the shortest child of a split).
    pub merge_fraction: f64,
    /// Edges holding less volume than this are never split (default 0: 1e-5 of an
    /// emitted edge's volume, `A0 l_e`).
    pub min_volume: f64,
    /// Height `z_c` defining the contact point (default 0.005; see
    /// [`super::contact`]).
    pub contact_height: f64,
    /// A free vertex faster than this stops the run as a runaway (default 1e3).
    pub max_speed: f64,
    /// Amplitude of the seeded lateral jitter of the nozzle vertices, per step
    /// (default 0: none; see [`crate::bc::Nozzle::jitter`]).
    pub jitter: f64,
    /// Seed of the jitter (default 1).
    pub seed: u64,
    /// The twisting model (default `physical`; see [`Twist`]).
    pub twist: Twist,
    /// Twisting modulus as a fraction of the physical one, with `twist = "reduced"`
    /// only (default [`DEFAULT_TWIST_FACTOR`], 1e-3).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub twist_factor: Option<f64>,
    /// Spin regulariser `eps`, with `twist = "free"` only (default
    /// [`DEFAULT_SPIN_PENALTY`], 1e-3; see [`crate::model::bend_twist`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spin_penalty: Option<f64>,
    /// Treatment of the capillary force in the step (default `transverse_implicit`).
    pub capillary: CapillaryMode,
    /// Lateral area in the surface energy (default `frustums`: the edges' cylinders
    /// joined by conical transitions, which adds the axial curvature; `cylinders`:
    /// the paper's slender limit, which from a vertical start sheds bulges from the
    /// nozzle region).
    pub capillary_area: CapillaryArea,
    /// The nominal edge lengths as checkpoints before 0.3 stored them (read, then
    /// moved into `l_far, l_near, decay, min_volume, merge_fraction` by
    /// [`Numerics::upgrade`]);
    /// refused in scenarios.
    #[serde(default, skip_serializing)]
    pub refine: Option<RefineProfile>,
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            preset: Preset::Default,
            h: 0.1,
            scheme: Scheme::Bdf2,
            emission_length: 0.0025,
            top_fraction: 3.0,
            landing: Landing::Project,
            capture: Capture::Exact,
            max_captures: 3,
            max_halvings: 5,
            landings_per_substep: 3.0,
            substep_rate: SubstepRate::Captures,
            substep_margin: 0.0,
            max_substeps: 16,
            l_far: 0.0,
            l_near: 0.005,
            decay: 0.1,
            merge_fraction: crate::adapt::MERGE_FRACTION,
            min_volume: 0.0,
            contact_height: 0.005,
            max_speed: 1e3,
            jitter: 0.0,
            seed: 1,
            twist: Twist::Physical,
            twist_factor: None,
            spin_penalty: None,
            capillary: CapillaryMode::default(),
            capillary_area: CapillaryArea::default(),
            refine: None,
        }
    }
}

thread_local! {
    /// Set while [`parse_toml`] checks a text: `[numerics]` tables are then read by
    /// the derived deserializer, whose errors point at the offending key's line.
    static PLAIN: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Read a `[numerics]` table through [`Numerics::from_table`] (the preset first,
/// then the table's fields): the `deserialize_with` of the scenario's table.
pub fn deserialize_with_preset<'de, D: Deserializer<'de>>(
    d: D,
) -> std::result::Result<Numerics, D::Error> {
    if PLAIN.with(|p| p.get()) {
        return Numerics::deserialize(d);
    }
    let table = toml::Table::deserialize(d)?;
    Numerics::from_table(table).map_err(serde::de::Error::custom)
}

/// Parse TOML text holding `[numerics]` tables (a scenario, a sweep file) with
/// their presets applied. The text is read twice: first with every `[numerics]`
/// table read as it is written, so that an unknown key or a bad value is reported
/// at its own line, then with the presets (whose merge would report errors at the
/// table's header). A syntax or value error is a one-line
/// [`StitchError::parse`](crate::error::StitchError::parse) naming `name` (the file).
pub fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    name: &str,
) -> crate::error::Result<T> {
    parse_toml_raw(text).map_err(|e| {
        crate::error::StitchError::parse(name, e.to_string().replace('\n', " ").trim().to_string())
    })
}

fn parse_toml_raw<T: serde::de::DeserializeOwned>(
    text: &str,
) -> std::result::Result<T, toml::de::Error> {
    struct Plain;
    impl Drop for Plain {
        fn drop(&mut self) {
            PLAIN.with(|p| p.set(false));
        }
    }
    {
        PLAIN.with(|p| p.set(true));
        let _reset = Plain;
        toml::from_str::<T>(text)?;
    }
    toml::from_str(text)
}

impl Numerics {
    /// The seed paper's numerics ([`Preset::Paper`]; docs/validation.md, The paper
    /// preset): `scheme = "euler"`, `h = 0.1`, `emission_length = 0.005`,
    /// `top_fraction = 1`, `landing = "roll_back_greedy"` (`capture = "exact"`, at
    /// most 3 captures per step before it is halved, up to 5 times),
    /// `landings_per_substep = 0`, `l_far = 0` (twice the emission length, 0.01),
    /// `l_near = 0.005`, `decay = 0.1`, `merge_fraction = 0`; the other fields are
    /// the defaults'.
    pub fn paper() -> Self {
        Numerics {
            preset: Preset::Paper,
            h: 0.1,
            scheme: Scheme::Euler,
            emission_length: 0.005,
            top_fraction: 1.0,
            landing: Landing::RollBackGreedy,
            capture: Capture::Exact,
            max_captures: 3,
            max_halvings: 5,
            landings_per_substep: 0.0,
            l_far: 0.0,
            l_near: 0.005,
            decay: 0.1,
            merge_fraction: 0.0,
            ..Numerics::default()
        }
    }

    /// The numerics of a `[numerics]` table: those of its `preset` (default
    /// `default`), with every other field the table writes overriding the preset's
    /// value. Unknown keys and bad values are errors naming the key.
    pub fn from_table(table: toml::Table) -> std::result::Result<Self, toml::de::Error> {
        let preset: Preset = match table.get("preset") {
            Some(v) => v.clone().try_into()?,
            None => Preset::Default,
        };
        let mut merged = toml::Table::try_from(preset.numerics())
            .expect("a preset's numerics serialise to a TOML table");
        merged.extend(table);
        merged.try_into()
    }

    /// Check every value; errors name the field as `numerics.FIELD`. Options that
    /// would do nothing are refused: `capture`, `max_captures` and `max_halvings`
    /// other than their defaults with `landing = "project"`, `decay` other than its
    /// default when the nominal length is uniform, `twist_factor` without
    /// `twist = "reduced"`, `spin_penalty` without `twist = "free"`; so is the 0.2
    /// name `twist = "compliant"`, which meant what is now `reduced`.
    pub fn validate(&self) -> Result<()> {
        let f = |s: &str| format!("numerics.{s}");
        require_positive(&f("h"), self.h)?;
        require_positive(&f("emission_length"), self.emission_length)?;
        require_positive(&f("top_fraction"), self.top_fraction)?;
        if self.top_fraction > 8.0 {
            return Err(StitchError::invalid(f("top_fraction"), "must be at most 8"));
        }
        require_non_negative(&f("l_far"), self.l_far)?;
        require_positive(&f("l_near"), self.l_near)?;
        require_positive(&f("decay"), self.decay)?;
        require_non_negative(&f("merge_fraction"), self.merge_fraction)?;
        if self.merge_fraction >= 0.5 {
            return Err(StitchError::invalid(
                f("merge_fraction"),
                format!(
                    "must be below 0.5 (a split's children are half their parent), got {}",
                    self.merge_fraction
                ),
            ));
        }
        require_non_negative(&f("min_volume"), self.min_volume)?;
        require_positive(&f("contact_height"), self.contact_height)?;
        require_positive(&f("max_speed"), self.max_speed)?;
        require_non_negative(&f("jitter"), self.jitter)?;
        require_non_negative(&f("landings_per_substep"), self.landings_per_substep)?;
        require_non_negative(&f("substep_margin"), self.substep_margin)?;
        if self.substep_margin >= 1.0 {
            return Err(StitchError::invalid(
                f("substep_margin"),
                format!("must be below 1, got {}", self.substep_margin),
            ));
        }
        if self.landings_per_substep == 0.0 {
            for (field, set) in [
                ("substep_rate", self.substep_rate != SubstepRate::Captures),
                ("substep_margin", self.substep_margin != 0.0),
            ] {
                if set {
                    return Err(StitchError::invalid(
                        f(field),
                        "has no effect with landings_per_substep = 0 (no sub-steps): remove it",
                    ));
                }
            }
        }
        if self.max_substeps == 0 {
            return Err(StitchError::invalid(
                f("max_substeps"),
                "must be at least 1",
            ));
        }
        if self.max_captures == 0 {
            return Err(StitchError::invalid(
                f("max_captures"),
                "must be at least 1",
            ));
        }
        if self.max_halvings > MAX_HALVINGS {
            return Err(StitchError::invalid(
                f("max_halvings"),
                format!(
                    "must be at most {MAX_HALVINGS} (2^{MAX_HALVINGS} sub-steps), got {}",
                    self.max_halvings
                ),
            ));
        }
        // "Has no effect" is judged against the preset's values: a preset may set a
        // field that a later override makes idle without the user having written it.
        let base = self.preset.numerics();
        if self.landing == Landing::Project {
            let d = &base;
            for (field, set) in [
                ("capture", self.capture != d.capture),
                ("max_captures", self.max_captures != d.max_captures),
                ("max_halvings", self.max_halvings != d.max_halvings),
            ] {
                if set {
                    return Err(StitchError::invalid(
                        f(field),
                        "has no effect with landing = \"project\" (no roll-back): remove it",
                    ));
                }
            }
        }
        if self.l_near == self.resolved_l_far() && self.decay != base.decay {
            return Err(StitchError::invalid(
                f("decay"),
                format!(
                    "has no effect: l_far = l_near = {} (a uniform nominal length); set \
                     l_far to vary the nominal length with height",
                    self.l_near
                ),
            ));
        }
        if self.twist == Twist::Compliant {
            return Err(StitchError::invalid(
                f("twist"),
                "\"compliant\" is ambiguous and no longer read: write \"reduced\" \
                 (twisting modulus x twist_factor, 1e-3: what \"compliant\" meant in 0.2) \
                 or \"free\" (no twisting modulus, spins tied by spin_penalty: the \
                 paper's twist-compliant thread)",
            ));
        }
        match (self.twist, self.twist_factor) {
            (Twist::Reduced, Some(c)) => require_positive(&f("twist_factor"), c)?,
            (_, Some(_)) => {
                return Err(StitchError::invalid(
                    f("twist_factor"),
                    "is used with twist = \"reduced\" only",
                ));
            }
            _ => {}
        }
        match (self.twist, self.spin_penalty) {
            (Twist::Free, Some(e)) => require_positive(&f("spin_penalty"), e)?,
            (_, Some(_)) => {
                return Err(StitchError::invalid(
                    f("spin_penalty"),
                    "is used with twist = \"free\" only",
                ));
            }
            _ => {}
        }
        if self.refine.is_some() {
            return Err(StitchError::invalid(
                f("refine"),
                "is the checkpoint form before 0.3: write l_far, l_near, decay and \
                 min_volume in [numerics]",
            ));
        }
        Ok(())
    }

    /// The derived defaults made explicit for a nozzle of area `a0`: `l_far = 0`
    /// becomes `2 l_e`, `min_volume = 0` becomes `1e-5 a0 l_e`, and the twisting
    /// model's parameter (`twist_factor` of `reduced`, `spin_penalty` of `free`) its
    /// default if absent.
    pub fn resolve(&mut self, a0: f64) {
        match self.twist {
            Twist::Reduced => {
                self.twist_factor.get_or_insert(DEFAULT_TWIST_FACTOR);
            }
            Twist::Free => {
                self.spin_penalty.get_or_insert(DEFAULT_SPIN_PENALTY);
            }
            _ => {}
        }
        if self.l_far <= 0.0 {
            self.l_far = 2.0 * self.emission_length;
        }
        if self.min_volume <= 0.0 {
            self.min_volume = 1e-5 * a0 * self.emission_length;
        }
    }

    /// `l_far` as [`resolve`](Self::resolve) makes it.
    pub fn resolved_l_far(&self) -> f64 {
        if self.l_far > 0.0 {
            self.l_far
        } else {
            2.0 * self.emission_length
        }
    }

    /// Make the numerics of a loaded checkpoint describe its state: the nominal
    /// lengths of a checkpoint written before 0.3 move into their fields, and the
    /// fields checkpoints before 0.3 did not hold are read from what the state uses
    /// (emission length and `top_fraction` from `nozzle`; twist and capillary
    /// treatment from `model`). On checkpoints written since, it only makes the
    /// twisting model's defaults explicit.
    pub fn upgrade(&mut self, nozzle: &Nozzle, model: &Model) {
        if let Some(r) = self.refine.take() {
            // Written before 0.3: implicit Euler without sub-steps, the only numerics
            // then (a checkpoint of 0.2 describes a state of those numerics).
            self.scheme = Scheme::Euler;
            self.landings_per_substep = 0.0;
            self.l_far = r.l_far;
            self.l_near = r.l_near;
            self.decay = r.decay;
            self.min_volume = r.min_volume;
            self.merge_fraction = r.merge_fraction;
        }
        self.emission_length = nozzle.emission_length;
        self.top_fraction = nozzle.top_fraction;
        self.capillary = model.capillary;
        self.capillary_area = model.capillary_area;
        match (model.twist_factor, model.spin_penalty) {
            (1.0, 0.0) => (self.twist, self.twist_factor) = (Twist::Physical, None),
            (f, 0.0) => (self.twist, self.twist_factor) = (Twist::Reduced, Some(f)),
            (0.0, e) => (self.twist, self.spin_penalty) = (Twist::Free, Some(e)),
            // A model built by hand with both terms: no scenario's twist; kept as read.
            _ => return,
        }
        if self.twist != Twist::Reduced {
            self.twist_factor = None;
        }
        if self.twist != Twist::Free {
            self.spin_penalty = None;
        }
    }

    /// The refinement profile of these numerics (resolved ones: `l_far > 0`).
    pub fn refine_profile(&self) -> RefineProfile {
        RefineProfile {
            l_far: self.l_far,
            l_near: self.l_near,
            decay: self.decay,
            min_volume: self.min_volume,
            merge_fraction: self.merge_fraction,
        }
    }

    /// Set the model's twisting modulus, spin regulariser, capillary treatment and
    /// lateral area from `twist`, `twist_factor`, `spin_penalty`, `capillary` and
    /// `capillary_area`.
    pub fn configure(&self, model: &mut Model) {
        let (factor, penalty) = match self.twist {
            Twist::Physical => (1.0, 0.0),
            Twist::Reduced => (self.twist_factor.unwrap_or(DEFAULT_TWIST_FACTOR), 0.0),
            Twist::Free => (0.0, self.spin_penalty.unwrap_or(DEFAULT_SPIN_PENALTY)),
            // Refused by `validate`; read as what it meant in 0.2.
            Twist::Compliant => (DEFAULT_TWIST_FACTOR, 0.0),
        };
        model.twist_factor = factor;
        model.spin_penalty = penalty;
        model.capillary = self.capillary;
        model.capillary_area = self.capillary_area;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_those_written_in_the_docs_and_resolve_from_the_emission_length() {
        let mut n = Numerics::default();
        n.validate().unwrap();
        assert_eq!((n.h, n.emission_length, n.top_fraction), (0.1, 0.0025, 3.0));
        assert_eq!((n.max_captures, n.max_halvings), (3, 5));
        assert_eq!(
            (n.l_far, n.l_near, n.decay, n.min_volume),
            (0.0, 0.005, 0.1, 0.0)
        );
        assert_eq!(n.resolved_l_far(), 0.005);
        n.resolve(2.0);
        assert_eq!(n.l_far, 0.005);
        assert_eq!(n.min_volume, 1e-5 * 2.0 * 0.0025);
        let mut m = Model::default();
        Numerics::default().configure(&mut m);
        assert_eq!((m.twist_factor, m.spin_penalty), (1.0, 0.0));
    }

    #[test]
    fn the_twisting_models_are_distinct_and_settable() {
        let mut m = Model::default();
        let reduced = Numerics {
            twist: Twist::Reduced,
            ..Numerics::default()
        };
        reduced.configure(&mut m);
        assert_eq!(
            (m.twist_factor, m.spin_penalty),
            (DEFAULT_TWIST_FACTOR, 0.0)
        );
        let compliant = Numerics {
            twist: Twist::Free,
            spin_penalty: Some(2e-3),
            ..Numerics::default()
        };
        compliant.validate().unwrap();
        compliant.configure(&mut m);
        assert_eq!((m.twist_factor, m.spin_penalty), (0.0, 2e-3));
        let paper = Model::twist_free(2e-3);
        assert_eq!((paper.twist_factor, paper.spin_penalty), (0.0, 2e-3));
    }

    fn table(text: &str) -> std::result::Result<Numerics, toml::de::Error> {
        Numerics::from_table(text.parse().unwrap())
    }

    #[test]
    fn the_paper_preset_resolves_to_the_values_of_its_docs() {
        let n = table("preset = \"paper\"").unwrap();
        assert_eq!(n, Numerics::paper());
        n.validate().unwrap();
        assert_eq!(n.preset, Preset::Paper);
        assert_eq!((n.h, n.scheme), (0.1, Scheme::Euler));
        assert_eq!((n.emission_length, n.top_fraction), (0.005, 1.0));
        assert_eq!(
            (n.landing, n.capture, n.max_captures, n.max_halvings),
            (Landing::RollBackGreedy, Capture::Exact, 3, 5)
        );
        assert_eq!(n.landings_per_substep, 0.0);
        assert_eq!((n.l_near, n.decay, n.merge_fraction), (0.005, 0.1, 0.0));
        assert_eq!(n.resolved_l_far(), 0.01, "twice the emission length");
        // The rest is the defaults'.
        let d = Numerics::default();
        assert_eq!(
            (n.contact_height, n.jitter, n.twist),
            (d.contact_height, d.jitter, d.twist)
        );
        assert_eq!(
            (n.capillary, n.capillary_area),
            (d.capillary, d.capillary_area)
        );
        // No preset, or the default one, is the defaults.
        assert_eq!(table("").unwrap(), d);
        assert_eq!(table("preset = \"default\"").unwrap(), d);
    }

    #[test]
    fn a_field_written_with_a_preset_overrides_its_value() {
        let n = table("preset = \"paper\"\nh = 0.05\nemission_length = 0.004").unwrap();
        assert_eq!((n.h, n.emission_length), (0.05, 0.004));
        assert_eq!(
            (n.scheme, n.landing),
            (Scheme::Euler, Landing::RollBackGreedy)
        );
        assert_eq!(
            n.resolved_l_far(),
            0.008,
            "l_far follows the emission length"
        );
        // In any order of the keys.
        let m = table("emission_length = 0.004\nh = 0.05\npreset = \"paper\"").unwrap();
        assert_eq!(m, n);
        // Back to a default value by writing it.
        let b = table("preset = \"paper\"\nscheme = \"bdf2\"\nlanding = \"project\"").unwrap();
        assert_eq!(
            (b.scheme, b.landing, b.emission_length),
            (Scheme::Bdf2, Landing::Project, 0.005)
        );
        b.validate().unwrap();
        // A uniform nominal length made by an override does not make the preset's
        // decay an idle option.
        let u = table("preset = \"paper\"\nl_near = 0.01").unwrap();
        u.validate().unwrap();
        let idle = table("preset = \"paper\"\nl_near = 0.01\ndecay = 0.2").unwrap();
        let e = idle.validate().unwrap_err().to_string();
        assert!(e.contains("numerics.decay"), "{e}");
    }

    #[test]
    fn a_bad_preset_or_field_is_an_error_naming_it() {
        let e = table("preset = \"papr\"").unwrap_err().to_string();
        assert!(
            e.contains("unknown variant `papr`") && e.contains("paper"),
            "{e}"
        );
        let e = table("preset = \"paper\"\nhh = 0.1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `hh`"), "{e}");
        let e = "papr".parse::<Preset>().unwrap_err();
        assert_eq!(
            e,
            "unknown numerics preset `papr` (the presets are default, paper)"
        );
        for name in Preset::NAMES {
            let p: Preset = name.parse().unwrap();
            assert_eq!((p.name(), p.numerics().preset), (name, p));
        }
    }
}
