//! MovingAI grid benchmark maps (`.map`, Sturtevant's format): a header `type octile`,
//! `height H`, `width W`, `map`, then H rows of W characters: `.` and `G` passable,
//! `@`, `O`, `T`, `W` and `S` blocked (out of bounds, trees, water and swamp alike are
//! not floor for a ground robot). Row 0 is the top (the largest y); the map's lower-left
//! corner is at (0, 0) and each character is a square cell of `cell_m` metres.

use super::{Cell, Floor, Limits, OccupancyGrid, ParseError, Site, SiteFormat};

/// The cell side when none is given, m: a one-cell doorway is twice the ground robot's
/// footprint, and a 64 × 64 map is a 16 × 16 m floor.
pub const DEFAULT_CELL_M: f64 = 0.25;

/// Parse a `.map` file with cells of `cell_m` metres.
pub fn parse(file: &str, bytes: &[u8], cell_m: f64, limits: &Limits) -> Result<Site, ParseError> {
    if !(cell_m.is_finite() && cell_m > 0.0 && cell_m <= 100.0) {
        return Err(ParseError::new(
            file,
            format!("{cell_m} m: must be a finite number > 0 and at most 100"),
        )
        .field("cell_m"));
    }
    let text = std::str::from_utf8(bytes)
        .map_err(|e| ParseError::new(file, format!("not UTF-8 text: {e}")))?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')));
    let mut header = |want: &str| -> Result<(usize, String), ParseError> {
        let (n, l) = lines.next().ok_or_else(|| {
            ParseError::new(file, format!("truncated: expected '{want}'")).field(want)
        })?;
        let mut words = l.split_whitespace();
        if words.next() != Some(want) {
            return Err(
                ParseError::new(file, format!("expected '{want}', found '{l}'"))
                    .at(n)
                    .field(want),
            );
        }
        Ok((n, words.collect::<Vec<_>>().join(" ")))
    };
    let (n, kind) = header("type")?;
    if kind != "octile" {
        return Err(
            ParseError::new(file, format!("'{kind}': only 'octile' maps are read"))
                .at(n)
                .field("type"),
        );
    }
    let mut dim = |want: &str| -> Result<usize, ParseError> {
        let (n, v) = header(want)?;
        v.parse::<usize>().ok().filter(|&d| d > 0).ok_or_else(|| {
            ParseError::new(file, format!("'{v}' is not a positive whole number"))
                .at(n)
                .field(want)
        })
    };
    let height = dim("height")?;
    let width = dim("width")?;
    match width.checked_mul(height) {
        Some(c) if c <= limits.max_cells => {}
        _ => {
            return Err(ParseError::new(
                file,
                format!(
                    "{width} × {height} cells is more than the limit of {}",
                    limits.max_cells
                ),
            )
            .field("size"));
        }
    }
    header("map")?;
    let mut rows: Vec<&str> = Vec::with_capacity(height);
    for _ in 0..height {
        let (n, l) = lines.next().ok_or_else(|| {
            ParseError::new(file, format!("truncated: {} of {height} rows", rows.len()))
                .field("map")
        })?;
        if l.len() != width {
            return Err(ParseError::new(
                file,
                format!("row of {} characters, width is {width}", l.chars().count()),
            )
            .at(n)
            .field("map"));
        }
        if let Some((col, c)) = l.char_indices().find(|&(_, c)| !".G@OTWS".contains(c)) {
            return Err(ParseError::new(
                file,
                format!("'{c}' at column {}: expected one of . G @ O T W S", col + 1),
            )
            .at(n)
            .field("map"));
        }
        rows.push(l);
    }
    let mut cells = Vec::with_capacity(width * height);
    for j in 0..height {
        for c in rows[height - 1 - j].bytes() {
            cells.push(if c == b'.' || c == b'G' {
                Cell::Free
            } else {
                Cell::Occupied
            });
        }
    }
    Ok(Site {
        format: SiteFormat::MovingAi,
        file: file.to_string(),
        floor: Floor::Grid(OccupancyGrid {
            width,
            height,
            cell_m,
            origin: [0.0, 0.0],
            cells,
        }),
        victims: Vec::new(),
        uav_start: None,
        ugv_start: None,
        skipped: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_from_the_top_and_blocked_characters() {
        let s = parse(
            "a.map",
            b"type octile\nheight 2\nwidth 3\nmap\n.G@\nTSW\n",
            0.5,
            &Limits::default(),
        )
        .unwrap();
        let Floor::Grid(g) = s.floor else { panic!() };
        assert_eq!((g.width, g.height, g.cell_m), (3, 2, 0.5));
        // the top row is row 1
        assert_eq!(&g.cells[3..], &[Cell::Free, Cell::Free, Cell::Occupied]);
        assert!(g.cells[..3].iter().all(|&c| c == Cell::Occupied));
    }

    #[test]
    fn bad_maps_name_their_line() {
        let l = Limits::default();
        let e = parse(
            "a.map",
            b"type octile\nheight 2\nwidth 3\nmap\n.G@\nT?W\n",
            0.5,
            &l,
        )
        .unwrap_err();
        assert_eq!((e.line, e.field.as_deref()), (Some(6), Some("map")));
        let e = parse(
            "a.map",
            b"type octile\nheight 2\nwidth 3\nmap\n.G@\n",
            0.5,
            &l,
        )
        .unwrap_err();
        assert!(e.message.contains("truncated"), "{e}");
        let e = parse(
            "a.map",
            b"type octile\nheight 99999\nwidth 99999\nmap\n",
            0.5,
            &l,
        )
        .unwrap_err();
        assert_eq!(e.field.as_deref(), Some("size"));
        let e = parse("a.map", b"type hex\n", 0.5, &l).unwrap_err();
        assert_eq!((e.line, e.field.as_deref()), (Some(1), Some("type")));
        let e = parse(
            "a.map",
            b"type octile\nheight 1\nwidth 1\nmap\n.\n",
            f64::NAN,
            &l,
        )
        .unwrap_err();
        assert_eq!(e.field.as_deref(), Some("cell_m"));
    }
}
