//! SVG to pixels with resvg: anti-aliased, with a font given by the caller (no system
//! fonts are looked up, so a picture is the same on every machine).

use std::sync::Arc;

use resvg::tiny_skia::{Pixmap, Transform};
use resvg::usvg;

use crate::AnimError;

/// Rasterizes SVG documents with one font for every family.
pub struct Rasterizer {
    resolver: usvg::FontdbResolver,
    options: usvg::Options,
}

impl std::fmt::Debug for Rasterizer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Rasterizer { .. }")
    }
}

impl Rasterizer {
    /// A rasterizer whose text is set in `font` (TrueType or OpenType data), whatever
    /// family a document names.
    pub fn new(font: &'static [u8]) -> Rasterizer {
        let resolver = usvg::FontdbResolver::new(move || {
            let mut db = usvg::fontdb::Database::new();
            db.load_font_data(font.to_vec());
            let family = db.faces().next().and_then(|f| f.families.first()).map(|f| f.0.clone());
            if let Some(family) = family {
                db.set_sans_serif_family(family.clone());
                db.set_serif_family(family.clone());
                db.set_monospace_family(family);
            }
            Arc::new(db)
        });
        let options = usvg::Options { font_family: "sans-serif".to_string(), ..Default::default() };
        Rasterizer { resolver, options }
    }

    /// `svg` drawn at `scale` pixels per SVG unit, as premultiplied RGBA.
    pub fn render(&self, svg: &str, scale: f32) -> Result<Pixmap, AnimError> {
        let resolvers = usvg::Resolvers { font: &self.resolver, ..Default::default() };
        let tree = usvg::Tree::from_str(svg, &self.options, &resolvers)
            .map_err(|e| AnimError::Render(e.to_string()))?;
        let size = tree.size();
        let (w, h) = ((size.width() * scale).ceil() as u32, (size.height() * scale).ceil() as u32);
        let mut pixmap = Pixmap::new(w.max(1), h.max(1))
            .ok_or_else(|| AnimError::Render(format!("cannot make a {w}x{h} picture")))?;
        pixmap.fill(resvg::tiny_skia::Color::WHITE);
        resvg::render(&tree, Transform::from_scale(scale, scale), &mut pixmap.as_mut());
        Ok(pixmap)
    }

    /// `svg` as a PNG file's bytes, at `scale` pixels per SVG unit.
    pub fn png(&self, svg: &str, scale: f32) -> Result<Vec<u8>, AnimError> {
        self.render(svg, scale)?.encode_png().map_err(|e| AnimError::Render(e.to_string()))
    }
}
