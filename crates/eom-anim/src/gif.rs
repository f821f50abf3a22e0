//! The GIF writer: each frame is the still SVG of that instant, rasterized; one palette for
//! the whole animation (NeuQuant over a few frames), and each frame stored as the rectangle
//! that changed, the unchanged pixels transparent, so files stay small.

use std::collections::HashMap;

use crate::AnimError;
use crate::frames::Frames;
use crate::raster::Rasterizer;
use crate::svg::{Options, still};

/// Most frames a GIF may have (about a minute at 25 frames per second).
pub const MAX_FRAMES: usize = 1500;

/// The animation of `panels` as a GIF file's bytes: frames at their sample times, played
/// at `o.speed`, the last one held `o.hold` seconds, looping.
pub fn gif(panels: &[Frames], o: &Options, raster: &Rasterizer) -> Result<Vec<u8>, AnimError> {
    let first = panels.first().ok_or(AnimError::Empty)?;
    let n = first.frames.len();
    if n == 0 {
        return Err(AnimError::Empty);
    }
    if n > MAX_FRAMES {
        return Err(AnimError::Options(format!(
            "{n} frames are more than a GIF of at most {MAX_FRAMES}"
        )));
    }
    let mut images = Vec::with_capacity(n);
    for k in 0..n {
        let svg = still(panels, o, k)?;
        images.push(raster.render(&svg, 1.0)?);
    }
    let (w, h) = (images[0].width(), images[0].height());
    if w > u32::from(u16::MAX) || h > u32::from(u16::MAX) {
        return Err(AnimError::Options(format!("a {w}x{h} picture is too large for a GIF")));
    }
    let (w16, h16) = (w as u16, h as u16);

    // One palette from the first, middle and last frames; index 255 is transparent.
    let mut sample = Vec::new();
    for k in [0, n / 2, n - 1] {
        sample.extend_from_slice(images[k].data());
    }
    let quant = color_quant::NeuQuant::new(10, 255, &sample);
    let mut palette = quant.color_map_rgb();
    palette.resize(256 * 3, 0);
    const CLEAR: u8 = 255;

    let mut out = Vec::new();
    {
        let mut enc = gif::Encoder::new(&mut out, w16, h16, &palette)
            .map_err(|e| AnimError::Render(e.to_string()))?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(|e| AnimError::Render(e.to_string()))?;
        let mut cache: HashMap<[u8; 4], u8> = HashMap::new();
        let mut index = |p: &[u8]| -> u8 {
            let key = [p[0], p[1], p[2], p[3]];
            *cache.entry(key).or_insert_with(|| quant.index_of(p) as u8)
        };
        let times: Vec<f64> = first.frames.iter().map(|f| f.t / o.speed).collect();
        let mut shown = 0.0f64;
        let mut previous: Option<Vec<u8>> = None;
        for (k, image) in images.iter().enumerate() {
            let pixels: Vec<u8> = image.data().chunks_exact(4).map(&mut index).collect();
            // Delays in hundredths of a second, rounded so that their sum keeps time.
            let until = if k + 1 < n { times[k + 1] - times[0] } else { shown + o.hold.max(0.04) };
            let delay = ((until - shown) * 100.0).round().max(2.0);
            shown += delay / 100.0;
            let (x0, y0, x1, y1) = match &previous {
                None => (0, 0, w as usize, h as usize),
                Some(prev) => changed(prev, &pixels, w as usize, h as usize),
            };
            let mut buffer = Vec::with_capacity((x1 - x0) * (y1 - y0));
            for y in y0..y1 {
                for x in x0..x1 {
                    let i = y * w as usize + x;
                    let same = previous.as_ref().is_some_and(|p| p[i] == pixels[i]);
                    buffer.push(if same { CLEAR } else { pixels[i] });
                }
            }
            let frame = gif::Frame {
                left: x0 as u16,
                top: y0 as u16,
                width: (x1 - x0) as u16,
                height: (y1 - y0) as u16,
                delay: delay.min(f64::from(u16::MAX)) as u16,
                dispose: gif::DisposalMethod::Keep,
                transparent: previous.is_some().then_some(CLEAR),
                buffer: buffer.into(),
                ..gif::Frame::default()
            };
            enc.write_frame(&frame).map_err(|e| AnimError::Render(e.to_string()))?;
            previous = Some(pixels);
        }
    }
    Ok(out)
}

/// The rectangle `[x0, x1) × [y0, y1)` where two frames differ (one pixel if none).
fn changed(a: &[u8], b: &[u8], w: usize, h: usize) -> (usize, usize, usize, usize) {
    let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
    for y in 0..h {
        for x in 0..w {
            if a[y * w + x] != b[y * w + x] {
                x0 = x0.min(x);
                y0 = y0.min(y);
                x1 = x1.max(x + 1);
                y1 = y1.max(y + 1);
            }
        }
    }
    if x0 >= x1 { (0, 0, 1, 1) } else { (x0, y0, x1, y1) }
}
