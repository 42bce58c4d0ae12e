//! Text with the symbols of the command line: hats, subscripts and superscripts,
//! rendered with the embedded DejaVu Sans font through `ab_glyph`.
//!
//! plotters' own text drawing places every glyph at the pen position without its
//! side bearing, so a combining mark (U+0302, the hat of `Ĥ`, `V̂`, `Ω̂`) lands
//! beside its letter instead of above it. Labels that carry symbols are drawn here
//! instead, glyph by glyph with their bearings and kerning; tick labels (plain
//! numbers) stay with plotters.
//!
//! Markup (everything else is literal, `_` and `^` included):
//! * `X\u{302}` — a hat centred above the letter `X` (`"H\u{302}"` is Ĥ);
//! * `_{...}` — subscript (`"\u{3A9}\u{302}_{c}"` is Ω̂ with subscript c);
//! * `^{...}` — superscript (`"(\u{3BD}\u{B2}/g)^{1/3}"`).

use ab_glyph::{Font, FontRef, Glyph, GlyphId, PxScale, ScaleFont, point};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::sync::OnceLock;

/// The combining circumflex accent.
pub const HAT: char = '\u{302}';

/// Fall height `Ĥ`.
pub const H_HAT: &str = "H\u{302}";
/// Belt speed `V̂`.
pub const V_HAT: &str = "V\u{302}";
/// Steady-coiling frequency `Ω̂_c`.
pub const OMEGA_C: &str = "\u{3A9}\u{302}_{c}";
/// Angular frequency `ω`.
pub const OMEGA: &str = "\u{3C9}";

/// The note every figure carries: all quantities are dimensionless, in the units
/// of docs/model.md (Units).
pub const DIMENSIONLESS: &str = "dimensionless: lengths in L* = (\u{3BD}\u{B2}/g)^{1/3}, \
                                 times in T* = (\u{3BD}/g\u{B2})^{1/3}";

fn font() -> &'static FontRef<'static> {
    static F: OnceLock<FontRef<'static>> = OnceLock::new();
    F.get_or_init(|| {
        // The embedded font is valid (a malformed file is a build defect, caught by
        // the tests below).
        FontRef::try_from_slice(super::FONT_BYTES).expect("embedded DejaVu Sans")
    })
}

/// A text style: size in pixels (the font's ascent-to-descent height, as in
/// plotters), colour, anchor, and direction (`vertical`: rotated a quarter turn,
/// reading upwards, as a y-axis label).
#[derive(Clone, Copy)]
pub struct Txt {
    /// Font size in pixels.
    pub size: f64,
    /// Colour.
    pub color: RGBColor,
    /// Horizontal anchor along the text.
    pub h: HPos,
    /// Vertical anchor: `Top` puts the top of the capitals at the position,
    /// `Center` their middle, `Bottom` the baseline.
    pub v: VPos,
    /// Rotated to read upwards.
    pub vertical: bool,
}

/// Positioned glyphs of a text, baseline at `y = 0`, pen from `x = 0`.
struct Layout {
    glyphs: Vec<Glyph>,
    width: f32,
    cap: f32,
}

impl Txt {
    /// Black text of `size` pixels, anchored at its left end, top of the capitals.
    pub fn new(size: f64) -> Self {
        Txt {
            size,
            color: BLACK,
            h: HPos::Left,
            v: VPos::Top,
            vertical: false,
        }
    }

    /// The same style in colour `c`.
    pub fn color(mut self, c: RGBColor) -> Self {
        self.color = c;
        self
    }

    /// The same style with anchor `(h, v)`.
    pub fn anchor(mut self, h: HPos, v: VPos) -> Self {
        self.h = h;
        self.v = v;
        self
    }

    /// The same style rotated to read upwards.
    pub fn vertical(mut self) -> Self {
        self.vertical = true;
        self
    }

    /// Width of `text` in pixels (along the text).
    pub fn width(&self, text: &str) -> f64 {
        f64::from(self.layout(text).width)
    }

    fn layout(&self, text: &str) -> Layout {
        let f = font();
        let size = self.size as f32;
        let cap = f
            .outline_glyph(f.glyph_id('H').with_scale(size))
            .map_or(0.73 * size, |g| -g.px_bounds().min.y);
        let mut glyphs: Vec<Glyph> = Vec::new();
        let mut pen = 0.0f32;
        let mut prev: Option<(GlyphId, f32)> = None;
        let mut chars = text.chars().peekable();
        // (scale, baseline shift) of the current run.
        let mut run = (size, 0.0f32);
        let mut in_group = false;
        while let Some(c) = chars.next() {
            if (c == '_' || c == '^') && chars.peek() == Some(&'{') && !in_group {
                chars.next();
                in_group = true;
                run = if c == '_' {
                    (0.72 * size, 0.2 * size)
                } else {
                    (0.72 * size, -0.4 * size)
                };
                prev = None;
                continue;
            }
            if c == '}' && in_group {
                in_group = false;
                run = (size, 0.0);
                prev = None;
                continue;
            }
            if c == HAT {
                if let Some(base) = glyphs.last().cloned() {
                    glyphs.push(hat_over(f, &base, run.0));
                }
                continue;
            }
            let sf = f.as_scaled(PxScale::from(run.0));
            let id = f.glyph_id(c);
            if let Some((p, s)) = prev
                && s == run.0
            {
                pen += sf.kern(p, id);
            }
            glyphs.push(id.with_scale_and_position(run.0, point(pen, run.1)));
            pen += sf.h_advance(id);
            prev = Some((id, run.0));
        }
        Layout {
            glyphs,
            width: pen,
            cap,
        }
    }

    /// Draw `text` on `area` with its anchor at `pos` (pixels of `area`).
    pub fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        pos: (i32, i32),
        text: &str,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let lay = self.layout(text);
        let ox = match self.h {
            HPos::Left => 0.0,
            HPos::Center => -0.5 * lay.width,
            HPos::Right => -lay.width,
        }
        .round() as i32;
        let oy = match self.v {
            VPos::Top => lay.cap,
            VPos::Center => 0.5 * lay.cap,
            VPos::Bottom => 0.0,
        }
        .round() as i32;
        let f = font();
        let mut px: Vec<((i32, i32), f32)> = Vec::new();
        for g in lay.glyphs {
            if let Some(o) = f.outline_glyph(g) {
                let b = o.px_bounds();
                let (bx, by) = (b.min.x as i32, b.min.y as i32);
                o.draw(|x, y, c| {
                    if c > 0.0 {
                        px.push(((bx + x as i32 + ox, by + y as i32 + oy), c.min(1.0)));
                    }
                });
            }
        }
        for ((lx, ly), c) in px {
            let p = if self.vertical {
                (pos.0 + ly, pos.1 - lx)
            } else {
                (pos.0 + lx, pos.1 + ly)
            };
            area.draw_pixel(p, &self.color.mix(f64::from(c)))?;
        }
        Ok(())
    }
}

/// The combining circumflex placed over the glyph `base`: centred on its ink and a
/// small gap above its top (the font's own placement suits lower-case letters only).
fn hat_over(f: &FontRef<'static>, base: &Glyph, size: f32) -> Glyph {
    let mark = f.glyph_id(HAT).with_scale_and_position(size, base.position);
    let (Some(b), Some(m)) = (f.outline_glyph(base.clone()), f.outline_glyph(mark.clone())) else {
        return mark;
    };
    let (b, m) = (b.px_bounds(), m.px_bounds());
    let dx = 0.5 * (b.min.x + b.max.x) - 0.5 * (m.min.x + m.max.x);
    let dy = (b.min.y - 0.07 * size) - m.max.y;
    let mut g = mark;
    g.position = point(g.position.x + dx, g.position.y + dy);
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hats_sit_above_their_letter_and_take_no_room() {
        let t = Txt::new(30.0);
        assert_eq!(t.width("H\u{302}V\u{302}"), t.width("HV"));
        let lay = t.layout(H_HAT);
        let f = font();
        let b = f.outline_glyph(lay.glyphs[0].clone()).unwrap().px_bounds();
        let m = f.outline_glyph(lay.glyphs[1].clone()).unwrap().px_bounds();
        // Centred on the letter (within a pixel), wholly above it.
        let (cb, cm) = (0.5 * (b.min.x + b.max.x), 0.5 * (m.min.x + m.max.x));
        assert!((cb - cm).abs() <= 1.0, "{cb} {cm}");
        assert!(m.max.y <= b.min.y, "{m:?} above {b:?}");
        // Sub- and superscripts are smaller and shifted; braces are markup.
        let plain = t.width("Ωc");
        let sub = t.width("Ω_{c}");
        assert!(sub < plain && sub > t.width("Ω"));
        // A bare underscore is literal.
        assert!(t.width("a_b") > t.width("ab"));
    }
}
