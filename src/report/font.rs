//! The one font every PNG plot sets its text in: DejaVu Sans, bundled in the binary
//! (`assets/fonts/`), so a picture is the same bytes on any machine and no system font is read.

use ab_glyph::FontRef;
use std::sync::OnceLock;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static FACE: OnceLock<FontRef<'static>> = OnceLock::new();

/// The bundled font, parsed once per process.
pub fn face() -> &'static FontRef<'static> {
    // NOTE: the bytes are compiled in and every picture test sets text with them: a font that
    // does not parse is a broken build, not a condition a run can meet.
    FACE.get_or_init(|| FontRef::try_from_slice(FONT).expect("assets/fonts/DejaVuSans.ttf parses"))
}
