//! Writing a drawn [`Figure`] to a file, shared by every plot of the crate (time plots, Bode
//! plots, histograms, envelopes): the format from the extension, the bundled font, the checks
//! before drawing, and for PNG the anti-aliasing and the encoding.
//!
//! plotters' bitmap backend draws lines and text without anti-aliasing, so a PNG is drawn at
//! [`SUPERSAMPLE`] times its size and averaged down (each output pixel the mean of a square of
//! drawn ones): edges get intermediate shades instead of stairs. The result is written by the
//! `png` crate at its best compression as an indexed image (a palette of 256 colours, one byte
//! per pixel): plots are mostly white with a few line colours and their blends, and the
//! rarest blends are drawn as the nearest kept colour ([`palette`]).

use super::{OutputError, create_parent};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::HashMap;
use std::path::Path;
use std::sync::OnceLock;

/// The bundled font (DejaVu Sans 2.37, subset; see `assets/README.md`).
const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans-subset.ttf");
/// The family name the bundled font is registered under.
pub(crate) const FONT_FAMILY: &str = "sans-serif";

/// A PNG is drawn at this many times its width and height, then averaged down.
pub(crate) const SUPERSAMPLE: u32 = 2;

/// The largest image drawn (output pixels), so that a huge width or panel count is refused
/// instead of allocating gigabytes.
pub(crate) const MAX_PIXELS: u64 = 20_000_000;

/// Something to draw: its size in output pixels, and how to draw it at a scale (1 for SVG,
/// [`SUPERSAMPLE`] for PNG; every length in pixels is multiplied by it).
pub(crate) trait Figure {
    /// Width and height (px).
    fn size(&self) -> (u32, u32);
    /// Draws the figure on `root`, every pixel length times `scale`.
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        scale: u32,
    ) -> Result<(), String>;
}

/// The image formats, chosen by file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Format {
    Png,
    Svg,
}

/// The format `path`'s extension names (`.png`, `.svg`, any case).
pub(crate) fn format_of(path: &Path) -> Result<Format, OutputError> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("png") => Ok(Format::Png),
        Some(e) if e.eq_ignore_ascii_case("svg") => Ok(Format::Svg),
        _ => Err(OutputError::UnsupportedFormat {
            path: path.to_path_buf(),
        }),
    }
}

/// Registers the bundled font with plotters, once per process.
pub(crate) fn register_font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT)
                .map_err(|_| "the bundled font could not be read".to_string())
        })
        .clone()
}

/// Draws `figure` into `path` (`.png` or `.svg` by the extension), creating its folder. Fails
/// on an unknown extension, an image without area or over [`MAX_PIXELS`], or a write error.
pub(crate) fn save_figure(figure: &impl Figure, path: &Path) -> Result<(), OutputError> {
    let format = format_of(path)?;
    let (width, height) = figure.size();
    if width == 0 || height == 0 {
        return Err(OutputError::NothingToPlot {
            reason: format!("the image size {width}×{height} px has no area"),
        });
    }
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(OutputError::NothingToPlot {
            reason: format!(
                "the image would be {width}×{height} px, more than {MAX_PIXELS} pixels; \
                 use fewer panels or a smaller size"
            ),
        });
    }
    let draw_error = |message: String| OutputError::Draw {
        path: path.to_path_buf(),
        message,
    };
    register_font().map_err(draw_error)?;
    create_parent(path)?;
    // The drawing library reports a file it cannot write in its own debug text: try the
    // file first, so that the error is the system's, with the path.
    let io_error = |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::create(path).map_err(io_error)?;
    match format {
        Format::Svg => {
            drop(file);
            let root = SVGBackend::new(path, (width, height)).into_drawing_area();
            figure.draw(&root, 1).map_err(draw_error)?;
            root.present().map_err(|e| draw_error(e.to_string()))
        }
        Format::Png => {
            let s = SUPERSAMPLE;
            let (big_w, big_h) = (width * s, height * s);
            let mut big = vec![255u8; big_w as usize * big_h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut big, (big_w, big_h)).into_drawing_area();
                figure.draw(&root, s).map_err(draw_error)?;
                root.present().map_err(|e| draw_error(e.to_string()))?;
            }
            let small = downsample(&big, width as usize, height as usize, s as usize);
            drop(big);
            write_png(file, &small, width, height).map_err(|e| match e {
                png::EncodingError::IoError(source) => io_error(source),
                other => draw_error(other.to_string()),
            })
        }
    }
}

/// Averages each `factor`×`factor` square of the RGB image `big` (`width·factor` wide) into one
/// pixel of a `width`×`height` image.
pub(crate) fn downsample(big: &[u8], width: usize, height: usize, factor: usize) -> Vec<u8> {
    let row = width * factor * 3;
    let n = (factor * factor) as u32;
    let mut out = Vec::with_capacity(width * height * 3);
    let mut sums = vec![0u32; width * 3];
    // a band of `factor` drawn rows makes one output row: each drawn row added square by square
    for band in big.chunks_exact(row * factor).take(height) {
        sums.fill(0);
        for drawn in band.chunks_exact(row) {
            for (sum, square) in sums.chunks_exact_mut(3).zip(drawn.chunks_exact(3 * factor)) {
                for p in square.chunks_exact(3) {
                    for c in 0..3 {
                        sum[c] += u32::from(p[c]);
                    }
                }
            }
        }
        out.extend(sums.iter().map(|&v| ((v + n / 2) / n) as u8));
    }
    out
}

/// The palette of the RGB image `rgb` (at most 256 colours) and each pixel's index into it:
/// the image's colours if it has that few, else its 256 most frequent ones, every other colour
/// drawn as the nearest of those (they are the rare in-between shades of anti-aliased edges).
pub(crate) fn palette(rgb: &[u8]) -> (Vec<u8>, Vec<u8>) {
    // Counted run by run of equal pixels (a plot's rows are mostly long runs of white), so
    // that the map is looked up once a run rather than once a pixel.
    let mut counts: HashMap<[u8; 3], usize> = HashMap::new();
    for (colour, run) in runs(rgb) {
        *counts.entry(colour).or_default() += run;
    }
    let mut by_count: Vec<([u8; 3], usize)> = counts.into_iter().collect();
    // Most frequent first; ties by colour, so the file is the same on every run.
    by_count.sort_unstable_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let kept: Vec<[u8; 3]> = by_count.iter().take(256).map(|c| c.0).collect();
    let mut index: HashMap<[u8; 3], u8> = HashMap::new();
    for (i, c) in kept.iter().enumerate() {
        index.insert(*c, i as u8);
    }
    for (c, _) in by_count.iter().skip(256) {
        let distance = |k: &[u8; 3]| -> i32 {
            (0..3)
                .map(|j| (i32::from(c[j]) - i32::from(k[j])).pow(2))
                .sum()
        };
        let nearest = (0..kept.len())
            .min_by_key(|&i| distance(&kept[i]))
            .unwrap_or(0);
        index.insert(*c, nearest as u8);
    }
    let mut pixels = Vec::with_capacity(rgb.len() / 3);
    for (colour, run) in runs(rgb) {
        pixels.extend(std::iter::repeat_n(index[&colour], run));
    }
    (kept.concat(), pixels)
}

/// The RGB image `rgb` as runs of equal pixels: each run's colour and length, in order.
fn runs(rgb: &[u8]) -> impl Iterator<Item = ([u8; 3], usize)> + '_ {
    let mut pixels = rgb.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).peekable();
    std::iter::from_fn(move || {
        let colour = pixels.next()?;
        let mut run = 1;
        while pixels.next_if_eq(&colour).is_some() {
            run += 1;
        }
        Some((colour, run))
    })
}

/// Writes the RGB image as an indexed PNG ([`palette`]).
fn write_png(
    file: std::fs::File,
    rgb: &[u8],
    width: u32,
    height: u32,
) -> Result<(), png::EncodingError> {
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_compression(png::Compression::Best);
    encoder.set_depth(png::BitDepth::Eight);
    let (colors, pixels) = palette(rgb);
    encoder.set_color(png::ColorType::Indexed);
    encoder.set_palette(colors);
    // Filters predict smooth gradients; they only hurt palette indices.
    encoder.set_filter(png::FilterType::NoFilter);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&pixels)?;
    writer.finish()
}

#[cfg(test)]
mod tests {
    use super::{downsample, palette};

    #[test]
    fn downsampling_averages_each_square() {
        // 4×2 image, factor 2 → 2×1: a black/white checker square and a uniform red one.
        let (k, w, r) = ([0u8, 0, 0], [255u8, 255, 255], [200u8, 0, 0]);
        let rows = [[k, w, r, r], [w, k, r, r]];
        let big: Vec<u8> = rows.iter().flatten().flatten().copied().collect();
        assert_eq!(downsample(&big, 2, 1, 2), vec![128, 128, 128, 200, 0, 0]);
    }

    #[test]
    fn a_palette_is_exact_for_few_colours_and_nearest_for_rare_ones() {
        let few: Vec<u8> = [[1u8, 2, 3], [4, 5, 6], [1, 2, 3]].concat();
        let (colors, pixels) = palette(&few);
        assert_eq!(colors, vec![1, 2, 3, 4, 5, 6]);
        assert_eq!(pixels, vec![0, 1, 0]);
        // 256 colours twice each, then one rare colour next to (11, 0, 0).
        let mut many: Vec<u8> = (0..=255u8).flat_map(|v| [v, 0, 0, v, 0, 0]).collect();
        many.extend([11, 1, 0]);
        let (colors, pixels) = palette(&many);
        assert_eq!(colors.len(), 3 * 256);
        let rare = pixels[pixels.len() - 1] as usize;
        assert_eq!(&colors[3 * rare..3 * rare + 3], &[11, 0, 0]);
        for (k, &i) in pixels[..512].iter().enumerate() {
            assert_eq!(colors[3 * i as usize], (k / 2) as u8);
        }
    }
}
