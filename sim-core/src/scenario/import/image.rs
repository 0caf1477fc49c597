//! Grey images of ROS maps, decoded with limits: PGM (P5 binary and P2 ASCII, 8- and
//! 16-bit, `#` comments in the header) by hand, PNG by the `png` crate with its
//! `Limits`. The declared width × height is checked against the cell limit before the
//! pixels are allocated.

use super::{Limits, ParseError};

/// A decoded image: one shade per pixel in `[0, maxval]`, row 0 the image's top row.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Grey {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// The largest shade (white).
    pub maxval: u16,
    /// `width × height` shades, row-major from the top row.
    pub shades: Vec<u16>,
    /// Opacity per pixel in [0, 255] when the image has an alpha channel.
    pub alpha: Option<Vec<u8>>,
}

fn check_cells(
    file: &str,
    width: usize,
    height: usize,
    limits: &Limits,
) -> Result<usize, ParseError> {
    if width == 0 || height == 0 {
        return Err(
            ParseError::new(file, format!("empty image ({width} × {height})")).field("size"),
        );
    }
    match width.checked_mul(height) {
        Some(n) if n <= limits.max_cells => Ok(n),
        _ => Err(ParseError::new(
            file,
            format!(
                "{width} × {height} pixels is more than the limit of {} cells",
                limits.max_cells
            ),
        )
        .field("size")),
    }
}

/// Decode a PGM or PNG image by its content (`P5`/`P2` or the PNG signature).
pub(crate) fn decode(file: &str, bytes: &[u8], limits: &Limits) -> Result<Grey, ParseError> {
    if bytes.starts_with(b"\x89PNG") {
        decode_png(file, bytes, limits)
    } else if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
        decode_pgm(file, bytes, limits)
    } else {
        Err(ParseError::new(file, "not a PGM (P5 or P2) or PNG image"))
    }
}

/// The PGM header's reader: whitespace-separated tokens, `#` to the end of a line a
/// comment, lines counted.
struct Header<'a> {
    bytes: &'a [u8],
    at: usize,
    line: usize,
}

impl Header<'_> {
    fn token(&mut self) -> Option<(&[u8], usize)> {
        loop {
            match self.bytes.get(self.at)? {
                b'#' => {
                    while let Some(&c) = self.bytes.get(self.at) {
                        if c == b'\n' {
                            break;
                        }
                        self.at += 1;
                    }
                }
                c if c.is_ascii_whitespace() => {
                    if *c == b'\n' {
                        self.line += 1;
                    }
                    self.at += 1;
                }
                _ => break,
            }
        }
        let start = self.at;
        while self
            .bytes
            .get(self.at)
            .is_some_and(|c| !c.is_ascii_whitespace() && *c != b'#')
        {
            self.at += 1;
        }
        Some((&self.bytes[start..self.at], self.line))
    }

    fn number(&mut self, file: &str, what: &str, max: u64) -> Result<u64, ParseError> {
        let line = self.line;
        let (tok, line) = self.token().ok_or_else(|| {
            ParseError::new(file, "truncated header")
                .at(line)
                .field(what)
        })?;
        std::str::from_utf8(tok)
            .ok()
            .and_then(|s| s.parse::<u64>().ok())
            .filter(|&v| v <= max)
            .ok_or_else(|| {
                ParseError::new(
                    file,
                    format!(
                        "'{}' is not a number up to {max}",
                        String::from_utf8_lossy(tok)
                    ),
                )
                .at(line)
                .field(what)
            })
    }
}

fn decode_pgm(file: &str, bytes: &[u8], limits: &Limits) -> Result<Grey, ParseError> {
    let ascii = bytes.starts_with(b"P2");
    let mut h = Header {
        bytes,
        at: 2,
        line: 1,
    };
    let width = h.number(file, "width", u32::MAX as u64)? as usize;
    let height = h.number(file, "height", u32::MAX as u64)? as usize;
    let maxval = h.number(file, "maxval", u32::MAX as u64)?;
    // No newline is read after a token: the reader is still on the maxval's line.
    let maxval_line = h.line;
    if maxval == 0 || maxval > 65_535 {
        return Err(
            ParseError::new(file, format!("{maxval} is out of range 1 to 65535"))
                .at(maxval_line)
                .field("maxval"),
        );
    }
    let n = check_cells(file, width, height, limits)?;
    let maxval = maxval as u16;
    let mut shades = Vec::new();
    if ascii {
        shades.reserve(n.min(bytes.len()));
        for _ in 0..n {
            let line = h.line;
            let (tok, line) = h.token().ok_or_else(|| {
                ParseError::new(file, format!("truncated: {} of {n} pixels", shades.len()))
                    .at(line)
                    .field("pixels")
            })?;
            let v = std::str::from_utf8(tok)
                .ok()
                .and_then(|s| s.parse::<u32>().ok())
                .filter(|&v| v <= u32::from(maxval))
                .ok_or_else(|| {
                    ParseError::new(
                        file,
                        format!(
                            "'{}' is not a shade from 0 to maxval {maxval}",
                            String::from_utf8_lossy(tok)
                        ),
                    )
                    .at(line)
                    .field("pixels")
                })?;
            shades.push(v as u16);
        }
    } else {
        // One whitespace byte ends the header.
        let start = h.at + 1;
        let per = if maxval < 256 { 1 } else { 2 };
        let need = n * per;
        let have = bytes.len().saturating_sub(start);
        if have < need {
            return Err(ParseError::new(
                file,
                format!("truncated: {have} bytes of pixels, {need} needed for {width} × {height}"),
            )
            .field("pixels"));
        }
        let raster = &bytes[start..start + need];
        shades = if per == 1 {
            raster.iter().map(|&b| u16::from(b)).collect()
        } else {
            raster
                .chunks_exact(2)
                .map(|c| u16::from_be_bytes([c[0], c[1]]))
                .collect()
        };
        if let Some(k) = shades.iter().position(|&v| v > maxval) {
            return Err(ParseError::new(
                file,
                format!(
                    "pixel {k} (row {}, column {}) is {}, above maxval {maxval}",
                    k / width,
                    k % width,
                    shades[k]
                ),
            )
            .field("pixels"));
        }
    }
    Ok(Grey {
        width,
        height,
        maxval,
        shades,
        alpha: None,
    })
}

fn decode_png(file: &str, bytes: &[u8], limits: &Limits) -> Result<Grey, ParseError> {
    let bad = |e: png::DecodingError| ParseError::new(file, format!("PNG: {e}"));
    // The decoder refuses to allocate more than this for the image (header checked first).
    let budget = limits.max_cells.saturating_mul(8);
    let mut decoder =
        png::Decoder::new_with_limits(std::io::Cursor::new(bytes), png::Limits { bytes: budget });
    decoder.set_transformations(png::Transformations::EXPAND);
    let header = decoder.read_header_info().map_err(bad)?;
    let (width, height) = (header.width as usize, header.height as usize);
    check_cells(file, width, height, limits)?;
    let mut reader = decoder.read_info().map_err(bad)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| ParseError::new(file, "PNG: image too large").field("size"))?;
    if size > budget {
        return Err(ParseError::new(file, "PNG: image too large").field("size"));
    }
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf).map_err(bad)?;
    let (colour, depth) = (info.color_type, info.bit_depth);
    let channels = colour.samples();
    let wide = depth == png::BitDepth::Sixteen;
    let sample = |k: usize| -> u16 {
        if wide {
            u16::from_be_bytes([buf[2 * k], buf[2 * k + 1]])
        } else {
            u16::from(buf[k])
        }
    };
    let maxval: u16 = if wide { 65_535 } else { 255 };
    let colours = match colour {
        png::ColorType::Grayscale | png::ColorType::GrayscaleAlpha => 1,
        _ => 3,
    };
    let has_alpha = matches!(
        colour,
        png::ColorType::GrayscaleAlpha | png::ColorType::Rgba
    );
    let n = width * height;
    let row = info.line_size / if wide { 2 } else { 1 };
    let mut shades = Vec::with_capacity(n);
    let mut alpha = has_alpha.then(|| Vec::with_capacity(n));
    for j in 0..height {
        for i in 0..width {
            let k = j * row + i * channels;
            // The mean of the colour channels, as map_server takes it.
            let sum: u32 = (0..colours).map(|c| u32::from(sample(k + c))).sum();
            shades.push((sum / colours as u32) as u16);
            if let Some(a) = alpha.as_mut() {
                let v = sample(k + colours);
                a.push(if wide { (v >> 8) as u8 } else { v as u8 });
            }
        }
    }
    Ok(Grey {
        width,
        height,
        maxval,
        shades,
        alpha,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p5_and_p2_with_comments_and_16_bit() {
        let l = Limits::default();
        let g = decode(
            "a.pgm",
            b"P5\n# made by hand\n3 2\n# c\n255\n\x00\x10\xff\x01\x02\x03",
            &l,
        )
        .unwrap();
        assert_eq!((g.width, g.height, g.maxval), (3, 2, 255));
        assert_eq!(g.shades, vec![0, 16, 255, 1, 2, 3]);
        let g = decode("a.pgm", b"P2 2 1 65535\n# x\n0 65535\n", &l).unwrap();
        assert_eq!(g.shades, vec![0, 65_535]);
        let g = decode("a.pgm", b"P5 2 1 1000\n\x00\x01\x03\xe8", &l).unwrap();
        assert_eq!(g.shades, vec![1, 1000]);
    }

    #[test]
    fn bad_headers_are_named_before_allocating() {
        let l = Limits::default();
        let e = decode("a.pgm", b"P5\n3 2\n0\n", &l).unwrap_err();
        assert_eq!((e.field.as_deref(), e.line), (Some("maxval"), Some(3)));
        let e = decode("a.pgm", b"P5 3 2 70000\n", &l).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("maxval"));
        // 4 billion cells declared in a 20-byte file: refused by the limit, not by memory.
        let e = decode("a.pgm", b"P5 65536 65536 255\n", &l).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("size"), "{e}");
        let e = decode("a.pgm", b"P5 3 2 255\n\x00\x00", &l).unwrap_err();
        assert!(e.message.contains("truncated"), "{e}");
        let e = decode("a.pgm", b"P2 2 1 255\n0 256\n", &l).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("pixels"));
        assert!(decode("a.pgm", b"GIF89a", &l).is_err());
    }
}
