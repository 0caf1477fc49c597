//! ROS `map_server` maps (docs/sites.md): the YAML (`image`, `resolution`, `origin`,
//! `negate`, `occupied_thresh`, `free_thresh`, optional `mode` `trinary` · `scale` ·
//! `raw`) and its PGM or PNG image, read as `map_server` reads them. The image's row 0
//! is its top (the largest y); pixel `p` of an image of largest shade `max` has
//! occupancy `(max − p) / max` (`p / max` with `negate`): occupied above
//! `occupied_thresh`, free below `free_thresh`, unknown between (in `scale` mode the
//! in-between values are kept by `map_server` as grades of occupancy; here they are not
//! floor, so unknown, and a transparent pixel is unknown too). In `raw` mode the shade
//! scaled to 0–255 is the occupancy in percent: 0 to `free_thresh × 100` free, from
//! `occupied_thresh × 100` to 100 occupied, anything else (255 included) unknown.

use super::image::{Grey, decode};
use super::{Cell, Floor, Limits, OccupancyGrid, ParseError, Site, SiteFormat};

/// How pixel shades become cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Occupied, free or unknown by the thresholds (the default).
    Trinary,
    /// As trinary, with transparent pixels unknown.
    Scale,
    /// Shades are occupancy percentages.
    Raw,
}

/// The YAML of a ROS map, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct MapYaml {
    /// The image file, relative to the YAML.
    pub image: String,
    /// Side of a pixel, m (> 0).
    pub resolution: f64,
    /// World pose of the image's lower-left pixel: x, y (m) and yaw (rad).
    pub origin: [f64; 3],
    /// Swap white and black.
    pub negate: bool,
    /// Occupancy above which a pixel is occupied, in [0, 1].
    pub occupied_thresh: f64,
    /// Occupancy below which a pixel is free, in [0, 1] and below `occupied_thresh`.
    pub free_thresh: f64,
    /// The interpretation of shades.
    pub mode: Mode,
}

fn yaml_error(file: &str, e: &yaml_serde::Error) -> ParseError {
    let err = ParseError::new(file, format!("not valid YAML: {e}"));
    match e.location() {
        Some(l) => err.at(l.line()),
        None => err,
    }
}

/// The line of `key:` in `text`, for errors about a key's value.
fn line_of(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| l.trim_start().starts_with(&format!("{key}:")))
        .map(|i| i + 1)
}

/// Parse and check a map's YAML. Errors name the key and its line.
pub fn parse_yaml(file: &str, bytes: &[u8]) -> Result<MapYaml, ParseError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| ParseError::new(file, format!("not UTF-8 text: {e}")))?;
    let value: yaml_serde::Value = yaml_serde::from_str(text).map_err(|e| yaml_error(file, &e))?;
    let map = value.as_mapping().ok_or_else(|| {
        ParseError::new(file, "expected a mapping of keys (image, resolution, …)")
    })?;
    let bad = |key: &str, message: String| {
        let e = ParseError::new(file, message).field(key);
        match line_of(text, key) {
            Some(l) => e.at(l),
            None => e,
        }
    };
    let get = |key: &str| map.get(yaml_serde::Value::String(key.into()));
    let number = |key: &str| -> Result<f64, ParseError> {
        let v = get(key).ok_or_else(|| bad(key, "missing".into()))?;
        v.as_f64()
            .or_else(|| v.as_i64().map(|i| i as f64))
            .ok_or_else(|| bad(key, format!("must be a number, not {v:?}")))
    };
    let image = match get("image") {
        Some(yaml_serde::Value::String(s)) if !s.trim().is_empty() => s.trim().to_string(),
        Some(v) => return Err(bad("image", format!("must be a file name, not {v:?}"))),
        None => return Err(bad("image", "missing".into())),
    };
    let resolution = number("resolution")?;
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(bad(
            "resolution",
            format!("{resolution} m: must be a finite number > 0"),
        ));
    }
    let origin = match get("origin") {
        Some(yaml_serde::Value::Sequence(s)) if s.len() == 3 || s.len() == 2 => {
            let mut o = [0.0; 3];
            for (k, v) in s.iter().enumerate() {
                o[k] = v
                    .as_f64()
                    .or_else(|| v.as_i64().map(|i| i as f64))
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| bad("origin", format!("[{k}] must be a finite number")))?;
            }
            o
        }
        Some(_) => return Err(bad("origin", "must be [x, y, yaw]".into())),
        None => return Err(bad("origin", "missing".into())),
    };
    let negate = match get("negate") {
        None => false,
        Some(yaml_serde::Value::Bool(b)) => *b,
        Some(v) => match v.as_i64() {
            Some(0) => false,
            Some(1) => true,
            _ => return Err(bad("negate", "must be 0 or 1".into())),
        },
    };
    let occupied_thresh = number("occupied_thresh")?;
    let free_thresh = number("free_thresh")?;
    for (key, t) in [
        ("occupied_thresh", occupied_thresh),
        ("free_thresh", free_thresh),
    ] {
        if !(0.0..=1.0).contains(&t) {
            return Err(bad(key, format!("{t} is outside [0, 1]")));
        }
    }
    if free_thresh > occupied_thresh {
        return Err(bad(
            "free_thresh",
            format!("{free_thresh} is above occupied_thresh {occupied_thresh}"),
        ));
    }
    let mode = match get("mode") {
        None => Mode::Trinary,
        Some(yaml_serde::Value::String(s)) => match s.as_str() {
            "trinary" => Mode::Trinary,
            "scale" => Mode::Scale,
            "raw" => Mode::Raw,
            other => {
                return Err(bad(
                    "mode",
                    format!("'{other}': expected trinary, scale or raw"),
                ));
            }
        },
        Some(v) => return Err(bad("mode", format!("must be a word, not {v:?}"))),
    };
    Ok(MapYaml {
        image,
        resolution,
        origin,
        negate,
        occupied_thresh,
        free_thresh,
        mode,
    })
}

/// The image's path inside the upload, relative to the YAML's folder: refused when it is
/// absolute or climbs out (`..`), so that a name in an upload never reaches outside it.
pub fn image_path(file: &str, meta: &MapYaml) -> Result<String, ParseError> {
    let p = meta.image.replace('\\', "/");
    let outside =
        p.starts_with('/') || p.as_bytes().get(1) == Some(&b':') || p.split('/').any(|s| s == "..");
    if outside {
        return Err(ParseError::new(
            file,
            format!(
                "'{}' names a path outside the upload (give it relative to the YAML, without '..')",
                meta.image
            ),
        )
        .field("image"));
    }
    let dir = file.replace('\\', "/");
    let dir = dir.rsplit_once('/').map_or("", |(d, _)| d);
    let joined = if dir.is_empty() {
        p
    } else {
        format!("{dir}/{p}")
    };
    Ok(super::normalise(&joined))
}

/// The cell of one pixel by the YAML's rules (module docs).
fn classify(meta: &MapYaml, grey: &Grey, k: usize) -> Cell {
    let max = f64::from(grey.maxval);
    let p = f64::from(grey.shades[k]);
    if meta.mode == Mode::Raw {
        let v = (p * 255.0 / max).round();
        return if v <= meta.free_thresh * 100.0 {
            Cell::Free
        } else if v >= meta.occupied_thresh * 100.0 && v <= 100.0 {
            Cell::Occupied
        } else {
            Cell::Unknown
        };
    }
    if meta.mode == Mode::Scale && grey.alpha.as_ref().is_some_and(|a| a[k] == 0) {
        return Cell::Unknown;
    }
    let occ = if meta.negate {
        p / max
    } else {
        (max - p) / max
    };
    if occ > meta.occupied_thresh {
        Cell::Occupied
    } else if occ < meta.free_thresh {
        Cell::Free
    } else {
        Cell::Unknown
    }
}

/// Read a map from its checked YAML and its image's bytes. A rotated map (origin yaw ≠
/// 0) is refused in words: its cells would not be the world's axes.
pub fn parse(
    file: &str,
    meta: &MapYaml,
    image_file: &str,
    image: &[u8],
    limits: &Limits,
) -> Result<Site, ParseError> {
    if meta.origin[2].abs() > 1e-9 {
        return Err(ParseError::new(
            file,
            format!(
                "a rotated map (origin yaw {} rad) is not supported: rotate the image instead",
                meta.origin[2]
            ),
        )
        .field("origin"));
    }
    let grey = decode(image_file, image, limits)?;
    let (w, h) = (grey.width, grey.height);
    let mut cells = Vec::with_capacity(w * h);
    // Row 0 of the grid is the image's bottom row.
    for j in 0..h {
        let row = h - 1 - j;
        for i in 0..w {
            cells.push(classify(meta, &grey, row * w + i));
        }
    }
    Ok(Site {
        format: SiteFormat::RosMap,
        file: file.to_string(),
        floor: Floor::Grid(OccupancyGrid {
            width: w,
            height: h,
            cell_m: meta.resolution,
            origin: [meta.origin[0], meta.origin[1]],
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

    const YAML: &str = "image: m.pgm\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    #[test]
    fn the_yaml_is_read_as_map_server_reads_it() {
        let m = parse_yaml("m.yaml", YAML.as_bytes()).unwrap();
        assert_eq!(m.image, "m.pgm");
        assert_eq!(m.origin, [-1.0, -2.0, 0.0]);
        assert!(!m.negate);
        assert_eq!(m.mode, Mode::Trinary);
        // 254 free, 0 occupied, 205 unknown; row 0 of the image is the top.
        let pgm = b"P5 2 2 255\n\xfe\x00\xcd\xfe";
        let s = parse("m.yaml", &m, "m.pgm", pgm, &Limits::default()).unwrap();
        let Floor::Grid(g) = s.floor else { panic!() };
        assert_eq!(g.at(0, 1), Cell::Free);
        assert_eq!(g.at(1, 1), Cell::Occupied);
        assert_eq!(g.at(0, 0), Cell::Unknown);
        assert_eq!(g.at(1, 0), Cell::Free);
        // negate swaps them
        let n = MapYaml {
            negate: true,
            ..m.clone()
        };
        let s = parse("m.yaml", &n, "m.pgm", pgm, &Limits::default()).unwrap();
        let Floor::Grid(g) = s.floor else { panic!() };
        assert_eq!((g.at(0, 1), g.at(1, 1)), (Cell::Occupied, Cell::Free));
        // raw: shades are percentages
        let r = MapYaml {
            mode: Mode::Raw,
            ..m
        };
        let s = parse(
            "m.yaml",
            &r,
            "m.pgm",
            b"P5 3 1 255\n\x00\x64\xff",
            &Limits::default(),
        )
        .unwrap();
        let Floor::Grid(g) = s.floor else { panic!() };
        assert_eq!(g.cells, vec![Cell::Free, Cell::Occupied, Cell::Unknown]);
    }

    #[test]
    fn bad_yaml_names_its_key_and_line() {
        let case = |text: &str| parse_yaml("m.yaml", text.as_bytes()).unwrap_err();
        let e = case(&YAML.replace("0.05", "-0.05"));
        assert_eq!((e.field.as_deref(), e.line), (Some("resolution"), Some(2)));
        let e = case(&YAML.replace("0.05", ".nan"));
        assert_eq!(e.field.as_deref(), Some("resolution"));
        let e = case(&YAML.replace("0.65", "1.5"));
        assert_eq!(
            (e.field.as_deref(), e.line),
            (Some("occupied_thresh"), Some(5))
        );
        let e = case(&YAML.replace("0.196", "0.9"));
        assert_eq!(
            e.field.as_deref(),
            Some("free_thresh"),
            "crossed thresholds"
        );
        let e = case(&YAML.replace("image: m.pgm\n", ""));
        assert_eq!(e.field.as_deref(), Some("image"));
        let e = case("image: [unclosed\n");
        assert!(e.line.is_some(), "{e}");
        let m = parse_yaml(
            "m.yaml",
            YAML.replace("m.pgm", "../../etc/passwd").as_bytes(),
        )
        .unwrap();
        assert_eq!(
            image_path("m.yaml", &m).unwrap_err().field.as_deref(),
            Some("image")
        );
        let m = parse_yaml("m.yaml", YAML.replace("m.pgm", "/etc/passwd").as_bytes()).unwrap();
        assert!(image_path("m.yaml", &m).is_err());
        let m = parse_yaml(
            "maps/m.yaml",
            YAML.replace("m.pgm", "./img/m.pgm").as_bytes(),
        )
        .unwrap();
        assert_eq!(image_path("maps/m.yaml", &m).unwrap(), "maps/img/m.pgm");
    }
}
