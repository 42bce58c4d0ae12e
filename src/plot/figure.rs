//! What every figure shares: font sizes, axis descriptions drawn with the symbols of
//! the command line ([`super::text`]), legends, and the note that all quantities are
//! dimensionless.

use super::text::{DIMENSIONLESS, Txt};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::ops::Range;

/// Title size (pixels).
pub const TITLE: f64 = 26.0;
/// Axis-description size.
pub const AXIS: f64 = 22.0;
/// Tick-label size.
pub const TICK: u32 = 18;
/// Legend and panel-caption size.
pub const LEGEND: f64 = 18.0;
/// Size of the dimensionless note.
pub const NOTE: f64 = 15.0;
/// Colour of secondary text (notes).
pub const GREY: RGBColor = RGBColor(90, 90, 90);

/// Height of the x label area that holds the tick labels and the axis description.
pub const X_AREA: u32 = 62;
/// Width of the y label area for tick labels of up to ~6 characters.
pub const Y_AREA: u32 = 88;

/// Result of drawing on an area.
pub type Drawn<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Pixel ranges of a chart's plotting area relative to `area` (plotters gives them
/// in absolute backend pixels).
pub fn relative<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: (Range<i32>, Range<i32>),
) -> (Range<i32>, Range<i32>) {
    let (bx, by) = area.get_base_pixel();
    (
        plot.0.start - bx..plot.0.end - bx,
        plot.1.start - by..plot.1.end - by,
    )
}

/// Draw the x description centred below the plotting area `plot` (pixels of
/// `area`, as from [`relative`]) in an x label area of `x_area` pixels, and the y
/// description reading upwards, centred beside it, in a y label area of `y_area`.
pub fn describe_axes<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: &(Range<i32>, Range<i32>),
    (x_area, y_area): (u32, u32),
    xdesc: &str,
    ydesc: &str,
) -> Drawn<DB> {
    let t = Txt::new(AXIS);
    let (xr, yr) = plot;
    if !xdesc.is_empty() {
        let y = yr.end + x_area as i32 - (0.3 * AXIS) as i32;
        t.anchor(HPos::Center, VPos::Bottom)
            .draw(area, ((xr.start + xr.end) / 2, y), xdesc)?;
    }
    if !ydesc.is_empty() {
        let x = xr.start - y_area as i32 + 4;
        t.anchor(HPos::Center, VPos::Top).vertical().draw(
            area,
            (x, (yr.start + yr.end) / 2),
            ydesc,
        )?;
    }
    Ok(())
}

/// The dimensionless note, right-aligned at the bottom-right corner of `area`.
pub fn note<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> Drawn<DB> {
    let (w, h) = area.dim_in_pixel();
    Txt::new(NOTE)
        .color(GREY)
        .anchor(HPos::Right, VPos::Bottom)
        .draw(area, (w as i32 - 8, h as i32 - 6), DIMENSIONLESS)
}

/// The title, centred at the top of `area`; returns the area below it.
pub fn title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, _) = area.dim_in_pixel();
    Txt::new(TITLE)
        .anchor(HPos::Center, VPos::Top)
        .draw(area, (w as i32 / 2, 10), text)?;
    Ok(area.margin((TITLE * 1.6) as u32, 0, 0, 0))
}

/// The symbol of a legend entry.
#[derive(Clone, Copy)]
pub enum Mark {
    /// A line of that colour and width.
    Line(RGBColor, u32),
    /// A dashed line.
    Dashed(RGBColor, u32),
    /// A filled dot of that radius.
    Dot(RGBColor, i32),
    /// A ring of that radius.
    Ring(RGBColor, i32),
    /// A filled dot inside a black ring.
    RingedDot(RGBColor, i32),
    /// A cross.
    Cross(RGBColor),
    /// A filled square.
    Square(RGBColor),
    /// No symbol (a line of text only).
    None,
}

/// Width and height in pixels of the legend box of `entries`.
pub fn legend_size(entries: &[(Mark, String)]) -> (i32, i32) {
    let t = Txt::new(LEGEND);
    let w = entries
        .iter()
        .map(|(m, s)| t.width(s) + if matches!(m, Mark::None) { 0.0 } else { 40.0 })
        .fold(0.0, f64::max);
    (
        w as i32 + 20,
        entries.len() as i32 * (LEGEND * 1.45) as i32 + 12,
    )
}

/// Draw a legend box with its top-left corner at `at` (pixels of `area`).
pub fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    entries: &[(Mark, String)],
) -> Drawn<DB> {
    if entries.is_empty() {
        return Ok(());
    }
    let (w, h) = legend_size(entries);
    let (x0, y0) = at;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + w, y0 + h)],
        WHITE.mix(0.88).filled(),
    ))?;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + w, y0 + h)],
        RGBColor(120, 120, 120).stroke_width(1),
    ))?;
    let t = Txt::new(LEGEND).anchor(HPos::Left, VPos::Center);
    let step = (LEGEND * 1.45) as i32;
    for (k, (m, s)) in entries.iter().enumerate() {
        let yc = y0 + 6 + step / 2 + k as i32 * step;
        let xm = x0 + 24;
        match *m {
            Mark::Line(c, wd) => area.draw(&PathElement::new(
                vec![(xm - 14, yc), (xm + 14, yc)],
                c.stroke_width(wd),
            ))?,
            Mark::Dashed(c, wd) => area.draw(&DashedPathElement::new(
                vec![(xm - 14, yc), (xm + 14, yc)],
                5,
                4,
                c.stroke_width(wd),
            ))?,
            Mark::Dot(c, r) => area.draw(&Circle::new((xm, yc), r, c.filled()))?,
            Mark::Ring(c, r) => area.draw(&Circle::new((xm, yc), r, c.stroke_width(1)))?,
            Mark::RingedDot(c, r) => {
                area.draw(&Circle::new((xm, yc), r, c.filled()))?;
                area.draw(&Circle::new((xm, yc), r + 2, BLACK.stroke_width(2)))?;
            }
            Mark::Cross(c) => area.draw(&Cross::new((xm, yc), 6, c.stroke_width(3)))?,
            Mark::Square(c) => area.draw(&Rectangle::new(
                [(xm - 6, yc - 6), (xm + 6, yc + 6)],
                c.filled(),
            ))?,
            Mark::None => {}
        }
        let tx = if matches!(m, Mark::None) {
            x0 + 10
        } else {
            x0 + 48
        };
        t.draw(area, (tx, yc), s)?;
    }
    Ok(())
}
