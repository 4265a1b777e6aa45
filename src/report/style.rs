//! What every figure shares: the font, the colours, the drawing error and rendering to PNG and SVG.

use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, register_font};

use crate::simulation::log::LoggedMode;

/// The font family every text element names. plotters' defaults (tick labels, legends) use it too.
pub(super) const FONT: &str = "sans-serif";

/// Sizes of text, px.
pub(super) const TITLE_SIZE: u32 = 26;
pub(super) const LABEL_SIZE: u32 = 20;
pub(super) const TICK_SIZE: u32 = 16;

/// Registers DejaVu Sans as the sans-serif font of plotters' ab_glyph text renderer, once per process.
///
/// The font is compiled into the binary (the `dejavu` crate embeds it), so a PNG has the same text on
/// every machine, with no system font or fontconfig needed. SVG files name the family and leave the
/// glyphs to the viewer, but plotters still measures text with this font to lay out legends and labels.
pub(super) fn register_fonts() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        // These bytes are a valid TrueType font, so registering cannot fail; if it did, text would be
        // missing from the PNGs and plotters would report the missing font as a drawing error naming
        // the file, which is how a failure surfaces here.
        // Only the regular face: every text is set in it (a bold request falls back to it), and each face
        // embedded is some 700 kB more binary.
        let _ = register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
    });
}

/// The paper's colours, a little darker than the pure ones so that thin lines read on white: Fig. 7
/// draws x, y, z in blue, red, green, Fig. 8 q1..q6 in blue, red, green, cyan, magenta, yellow, and
/// Fig. 9 the error components in blue, red, green.
pub(super) const PAPER: [RGBColor; 6] = [
    RGBColor(0, 70, 220),
    RGBColor(220, 20, 30),
    RGBColor(0, 150, 40),
    RGBColor(0, 180, 200),
    RGBColor(200, 0, 200),
    RGBColor(215, 185, 0),
];

/// The tracking reference: the paper draws it yellow (Figs. 5–6); a dark gold reads on white.
pub(super) const REFERENCE: RGBColor = RGBColor(230, 160, 0);

/// Bad regions, and the time the reference spends in one.
pub(super) const BAD_REGION: RGBColor = RGBColor(220, 20, 30);

/// The colour of each mode, in the 3-D path, the mode timeline and V(t).
pub(super) fn mode_color(mode: LoggedMode) -> RGBColor {
    match mode {
        LoggedMode::Approach => RGBColor(0, 70, 220),
        LoggedMode::Surface => RGBColor(130, 60, 190),
        LoggedMode::Tracking => RGBColor(20, 20, 20),
        LoggedMode::Fault => RGBColor(255, 110, 0),
    }
}

/// Every mode, in the order a run goes through them.
pub(super) const MODES: [LoggedMode; 4] = [
    LoggedMode::Approach,
    LoggedMode::Surface,
    LoggedMode::Tracking,
    LoggedMode::Fault,
];

/// A drawing failure, as the one line the report's error carries.
#[derive(Debug)]
pub(super) struct DrawError(pub(super) String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawError {
    fn from(error: DrawingAreaErrorKind<E>) -> Self {
        DrawError(error.to_string())
    }
}

/// A figure that draws itself on any plotters backend.
pub(super) trait Figure {
    /// Width and height, px (the SVG's user units).
    fn size(&self) -> (u32, u32);

    /// Draws the figure on `root`, which is the whole canvas.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>;
}

/// The figure as PNG bytes (8-bit RGB).
pub(super) fn render_png<F: Figure>(figure: &F) -> Result<Vec<u8>, String> {
    let (w, h) = figure.size();
    let mut pixels = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        figure.draw(&root).map_err(|e| e.0)?;
        root.present().map_err(|e| e.to_string())?;
    }
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer
        .write_image_data(&pixels)
        .map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(bytes)
}

/// The figure as SVG text.
pub(super) fn render_svg<F: Figure>(figure: &F) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, figure.size()).into_drawing_area();
        figure.draw(&root).map_err(|e| e.0)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// Says `note` in the middle of the canvas: what a figure shows when it has nothing to draw.
pub(super) fn draw_note<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    note: &str,
) -> Result<(), DrawError> {
    let (w, h) = root.dim_in_pixel();
    let style = TextStyle::from((FONT, LABEL_SIZE).into_font())
        .color(&RGBColor(90, 90, 90))
        .pos(Pos::new(HPos::Center, VPos::Center));
    root.draw(&Text::new(note, (w as i32 / 2, h as i32 / 2), style))?;
    Ok(())
}
