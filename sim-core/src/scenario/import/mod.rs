//! Sites: the maps and worlds robotics people already have, read into scenarios
//! (docs/sites.md). One pure parser per format — [`ros_map`] (a ROS `map_server` YAML and
//! its PGM or PNG image), [`webots`] (a `.wbt` world, R2022a and later), [`movingai`] (a
//! grid benchmark `.map`) — each taking bytes and [`Limits`] and returning a [`Site`] or a
//! [`ParseError`] naming the file, line and field; no file system and no service inside
//! (the CLI reads files, the API hands uploaded parts). [`to_scenario`] is the conversion
//! of its own (`convert.rs`): occupied cells become walls merged into few boxes, unknown
//! space becomes blocked boxes, victims come from the file or are placed by seed, start
//! poses from the file or a stated rule, and the drone's coverage path covers the floor.
//!
//! ```
//! use sim_core::scenario::import::{self, ImportOptions, Limits, Upload};
//! let map = b"type octile\nheight 4\nwidth 6\nmap\n@@@@@@\n@....@\n@....@\n@@@@@@\n";
//! let files = [Upload { name: "tiny.map".into(), bytes: map.to_vec() }];
//! let opts = ImportOptions { victims: Some(1), cell_m: Some(1.0), ..Default::default() };
//! let imported = import::import(&files, &opts, &Limits::default()).unwrap();
//! assert_eq!(imported.scenario.victims.len(), 1);
//! imported.scenario.validate().unwrap();
//! ```

mod convert;
mod image;
pub mod movingai;
mod rects;
pub mod ros_map;
pub mod webots;

pub(crate) use convert::place_victims;
pub use convert::{
    DEFAULT_WALL_HEIGHT, PAD_CLEARANCE, SITE_ALTITUDE_MARGIN, UNKNOWN_BOX, WALL_BOX, is_site,
    to_scenario,
};
pub use rects::merge_rectangles;

use super::{Arena, Obstacle, Pose2, Pose3, Scenario, Victim};

/// What a parser may allocate: checked against a file's declared dimensions *before*
/// anything of that size is allocated.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Limits {
    /// Most grid cells (width × height) of a raster map. The default, 4,000,000, is a
    /// 100 × 100 m site at 0.05 m.
    pub max_cells: usize,
    /// Largest input file, bytes (default 64 MiB).
    pub max_bytes: usize,
    /// Most nodes of a Webots world (default 100,000).
    pub max_nodes: usize,
    /// Deepest nesting of a Webots world's nodes and lists (default 64).
    pub max_depth: usize,
}

/// Most cells of a site by default: 2,000 × 2,000 (100 × 100 m at 0.05 m).
pub const MAX_SITE_CELLS: usize = 4_000_000;

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_cells: MAX_SITE_CELLS,
            max_bytes: 64 << 20,
            max_nodes: 100_000,
            max_depth: 64,
        }
    }
}

/// Why a file was refused: the file, the line (1-based) and the field where known, and
/// what was wrong. Displayed as one line: `map.yaml:3: resolution: must be > 0`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct ParseError {
    /// The file (its name as uploaded or given).
    pub file: String,
    /// The line, 1-based, where the problem is.
    pub line: Option<usize>,
    /// The field (a YAML key, a Webots node or field, a header word).
    pub field: Option<String>,
    /// What was wrong.
    pub message: String,
}

impl std::fmt::Display for ParseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        f.write_str(": ")?;
        if let Some(field) = &self.field {
            write!(f, "{field}: ")?;
        }
        f.write_str(&self.message)
    }
}

impl ParseError {
    /// An error about `file` as a whole.
    pub fn new(file: &str, message: impl Into<String>) -> Self {
        Self {
            file: file.to_string(),
            line: None,
            field: None,
            message: message.into(),
        }
    }

    /// The same error at `line`.
    pub fn at(mut self, line: usize) -> Self {
        self.line = Some(line);
        self
    }

    /// The same error about `field`.
    pub fn field(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }
}

/// One cell of an occupancy grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cell {
    /// Floor a robot may drive and a victim may lie on.
    Free,
    /// A wall or other obstacle.
    Occupied,
    /// Not known to be either: not floor (no robot drives there, no victim lies there).
    Unknown,
}

/// A raster site: cells of `cell_m` metres, row 0 the lowest y (the images' top row is
/// the last row here), column 0 the lowest x.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    /// Cells along x.
    pub width: usize,
    /// Cells along y.
    pub height: usize,
    /// Side of a cell, m.
    pub cell_m: f64,
    /// World position of the lower-left corner of cell (0, 0), m.
    pub origin: [f64; 2],
    /// `width × height` cells, row-major from row 0.
    pub cells: Vec<Cell>,
}

impl OccupancyGrid {
    /// The cell at column `i`, row `j`.
    pub fn at(&self, i: usize, j: usize) -> Cell {
        self.cells[j * self.width + i]
    }
}

/// What a site's floor is made of.
#[derive(Debug, Clone, PartialEq)]
pub enum Floor {
    /// A raster map (ROS, MovingAI): walls and unknown space come from its cells.
    Grid(OccupancyGrid),
    /// A world of solids (Webots): an arena and its obstacles as they are.
    Solids {
        /// The floor and its walls.
        arena: Arena,
        /// Rocks and boxes.
        obstacles: Vec<Obstacle>,
    },
}

/// Which format a site came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SiteFormat {
    /// A ROS `map_server` YAML with its image.
    RosMap,
    /// A Webots `.wbt` world.
    Webots,
    /// A MovingAI `.map` grid.
    MovingAi,
}

impl SiteFormat {
    /// The name used in messages and docs (`ros_map`, `webots`, `movingai`).
    pub fn as_str(self) -> &'static str {
        match self {
            SiteFormat::RosMap => "ros_map",
            SiteFormat::Webots => "webots",
            SiteFormat::MovingAi => "movingai",
        }
    }
}

/// A parsed site, before conversion: its floor, the victims and start poses the file has,
/// and what was skipped (named, one entry per kind of thing with its count).
#[derive(Debug, Clone, PartialEq)]
pub struct Site {
    /// The format read.
    pub format: SiteFormat,
    /// The main file's name.
    pub file: String,
    /// The floor.
    pub floor: Floor,
    /// Victims in the file (Webots), in file order.
    pub victims: Vec<Victim>,
    /// The drone's start in the file (Webots `Mavic2Pro`).
    pub uav_start: Option<Pose3>,
    /// The ground robot's start in the file.
    pub ugv_start: Option<Pose2>,
    /// What was not imported, named: `"DirectionalLight (2)"`, `"Solid 'lamp': Sphere"`.
    pub skipped: Vec<String>,
}

/// How a site becomes a scenario; every field has a stated default.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ImportOptions {
    /// The scenario's name (default: the main file's stem).
    pub name: Option<String>,
    /// Place this many victims by seed on reachable floor instead of the file's (needed
    /// when the file has none).
    pub victims: Option<u32>,
    /// Seed of the victims' placement (default 0).
    pub seed: u64,
    /// Height of walls made from occupied cells, m (default [`DEFAULT_WALL_HEIGHT`]).
    pub wall_height: Option<f64>,
    /// Cell side of a MovingAI map, m (default [`movingai::DEFAULT_CELL_M`]).
    pub cell_m: Option<f64>,
    /// The start point (x, y) of both robots, overriding the file's or the rule's.
    pub start: Option<[f64; 2]>,
}

/// One uploaded or read file: its name (a relative path, as the YAML names its image)
/// and its bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Upload {
    /// The file's name as given.
    pub name: String,
    /// Its content.
    pub bytes: Vec<u8>,
}

/// An imported scenario and what was skipped on the way.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    /// The scenario, validated.
    pub scenario: Scenario,
    /// The format read.
    pub format: SiteFormat,
    /// What the file held that was not imported, named.
    pub skipped: Vec<String>,
}

/// The format of `name` with these first bytes: a `.wbt` or `#VRML_SIM` header is
/// Webots, a `.map` or `type ` header is MovingAI, a `.yaml`/`.yml` is a ROS map.
pub fn detect(name: &str, bytes: &[u8]) -> Option<SiteFormat> {
    let lower = name.to_ascii_lowercase();
    if lower.ends_with(".wbt") || bytes.starts_with(b"#VRML_SIM") {
        Some(SiteFormat::Webots)
    } else if lower.ends_with(".map") || bytes.starts_with(b"type ") {
        Some(SiteFormat::MovingAi)
    } else if lower.ends_with(".yaml") || lower.ends_with(".yml") {
        Some(SiteFormat::RosMap)
    } else {
        None
    }
}

/// Import a site from its files: one `.wbt` or `.map`, or a ROS YAML and the image it
/// names (found among `files` by the name the YAML gives, which must be a relative path
/// inside the upload). The format comes from the main file's name and content.
pub fn import(
    files: &[Upload],
    opts: &ImportOptions,
    limits: &Limits,
) -> Result<Imported, ParseError> {
    let main = files
        .iter()
        .find(|f| detect(&f.name, &f.bytes).is_some())
        .ok_or_else(|| {
            ParseError::new(
                files.first().map_or("upload", |f| f.name.as_str()),
                "not a site: expected a ROS map .yaml (with its image), a Webots .wbt or a MovingAI .map",
            )
        })?;
    for f in files {
        if f.bytes.len() > limits.max_bytes {
            return Err(ParseError::new(
                &f.name,
                format!(
                    "too large: {} bytes (at most {})",
                    f.bytes.len(),
                    limits.max_bytes
                ),
            ));
        }
    }
    let site = match detect(&main.name, &main.bytes) {
        Some(SiteFormat::Webots) => webots::parse(&main.name, &main.bytes, limits)?,
        Some(SiteFormat::MovingAi) => movingai::parse(
            &main.name,
            &main.bytes,
            opts.cell_m.unwrap_or(movingai::DEFAULT_CELL_M),
            limits,
        )?,
        Some(SiteFormat::RosMap) | None => {
            let meta = ros_map::parse_yaml(&main.name, &main.bytes)?;
            let wanted = ros_map::image_path(&main.name, &meta)?;
            let image = files
                .iter()
                .find(|f| normalise(&f.name) == wanted)
                .or_else(|| {
                    // An upload's parts carry bare file names: match the image's.
                    let base = wanted.rsplit('/').next().unwrap_or(&wanted);
                    files
                        .iter()
                        .find(|f| f.name != main.name && normalise(&f.name) == base)
                })
                .ok_or_else(|| {
                    ParseError::new(&main.name, format!("the image '{}' is missing", meta.image))
                        .field("image")
                })?;
            ros_map::parse(&main.name, &meta, &image.name, &image.bytes, limits)?
        }
    };
    let skipped = site.skipped.clone();
    let format = site.format;
    let scenario = to_scenario(&site, opts)?;
    Ok(Imported {
        scenario,
        format,
        skipped,
    })
}

/// A relative path with `./` segments removed.
fn normalise(name: &str) -> String {
    name.split('/')
        .filter(|s| !s.is_empty() && *s != ".")
        .collect::<Vec<_>>()
        .join("/")
}

/// The stem of a file name (`maps/depot.yaml` → `depot`).
pub(crate) fn stem(file: &str) -> &str {
    let base = file.rsplit(['/', '\\']).next().unwrap_or(file);
    base.rsplit_once('.').map_or(base, |(s, _)| s)
}

#[cfg(test)]
mod tests;
