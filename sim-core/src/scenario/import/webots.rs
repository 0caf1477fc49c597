//! Webots worlds (`.wbt`, R2022a and later: z up, ENU), read as a scenario (docs/sites.md).
//!
//! Read: `RectangleArena` (translation, floorSize, wallHeight, wallThickness) or `Floor`
//! (size; walls 0.1 m, `RectangleArena`'s default height) as the arena; `Rock` (scale),
//! `SolidBox` and `WoodenBox` (size) as obstacles, and the apartment `Wall` and `Window`
//! (size, standing on their origin) as walls; any `Solid` (or node with `children`)
//! whose children hold a `Shape` with `Box` geometry, or `Cylinder` geometry as its
//! bounding box, through `Transform`/`Pose`/`Group` nesting; `DEF`/`USE`;
//! `RescueVictimFaceUp` as a lying victim, `RescueVictimSitting` and `Pedestrian` as
//! sitting ones (the model has no standing posture); the `Mavic2Pro`'s and the ground
//! robot's (`SurveyorSrv1`, `E-puck`, `Pioneer3at`, `Pioneer3dx`, `TurtleBot3Burger`,
//! `Rosbot`, `Khepera4`, `TiagoLite`, `Tiago`) poses as the start poses. Anything else is skipped and named in
//! [`Site::skipped`]. A Y-up world (R2021b and older, or `coordinateSystem "NUE"`) is
//! refused in words: Webots converts it when it is opened and saved in R2022a.
//!
//! A yaw is the heading of a node's rotated x axis; a tilt (a rotation not about z) of an
//! obstacle is dropped and named in the skipped list. Victims keep their axis-angle
//! rotation as written when no parent turns them.

use std::collections::HashMap;

use nalgebra::{Unit, UnitQuaternion, Vector3};

use super::super::{Arena, AxisAngle, BoxObstacle, Obstacle, Pose2, Pose3, Posture, Rock, Victim};
use super::{Floor, Limits, ParseError, Site, SiteFormat};

/// The ground robots whose pose is the UGV's start.
pub const GROUND_ROBOTS: &[&str] = &[
    "SurveyorSrv1",
    "E-puck",
    "Pioneer3at",
    "Pioneer3dx",
    "TurtleBot3Burger",
    "Rosbot",
    "Khepera4",
    "TiagoLite",
    "Tiago",
];

mod tokens;

use tokens::{Tok, tokenize};

/// A field's value.
#[derive(Debug, Clone, PartialEq)]
enum Value {
    /// Numbers, strings and booleans (booleans as 1 and 0).
    Scalars(Vec<Scalar>),
    Node(Box<Node>),
    List(Vec<Value>),
    Null,
}

#[derive(Debug, Clone, PartialEq)]
enum Scalar {
    Num(f64),
    Str(String),
}

#[derive(Debug, Clone, PartialEq)]
struct Node {
    kind: String,
    def: Option<String>,
    fields: Vec<(String, Value)>,
    line: usize,
}

impl Node {
    fn get(&self, name: &str) -> Option<&Value> {
        self.fields.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }

    fn numbers<const N: usize>(
        &self,
        file: &str,
        name: &str,
    ) -> Result<Option<[f64; N]>, ParseError> {
        let Some(v) = self.get(name) else {
            return Ok(None);
        };
        let bad = || {
            ParseError::new(file, format!("expected {N} number(s)"))
                .at(self.line)
                .field(format!("{}.{name}", self.kind))
        };
        let Value::Scalars(s) = v else {
            return Err(bad());
        };
        if s.len() != N {
            return Err(bad());
        }
        let mut out = [0.0; N];
        for (o, x) in out.iter_mut().zip(s) {
            match x {
                Scalar::Num(v) if v.is_finite() => *o = *v,
                _ => return Err(bad()),
            }
        }
        Ok(Some(out))
    }

    fn text(&self, name: &str) -> Option<&str> {
        match self.get(name) {
            Some(Value::Scalars(s)) => match s.first() {
                Some(Scalar::Str(t)) => Some(t),
                _ => None,
            },
            _ => None,
        }
    }

    fn children(&self) -> Vec<&Node> {
        match self.get("children") {
            Some(Value::List(items)) => items
                .iter()
                .filter_map(|v| match v {
                    Value::Node(n) => Some(n.as_ref()),
                    _ => None,
                })
                .collect(),
            Some(Value::Node(n)) => vec![n.as_ref()],
            _ => Vec::new(),
        }
    }
}

struct Parser<'a> {
    file: &'a str,
    toks: Vec<(Tok, usize)>,
    at: usize,
    defs: HashMap<String, Node>,
    nodes: usize,
    limits: &'a Limits,
    skipped: Vec<String>,
}

fn count(n: &Node) -> usize {
    1 + n.fields.iter().map(|(_, v)| count_value(v)).sum::<usize>()
}

fn count_value(v: &Value) -> usize {
    match v {
        Value::Node(n) => count(n),
        Value::List(items) => items.iter().map(count_value).sum(),
        Value::Scalars(_) | Value::Null => 0,
    }
}

impl Parser<'_> {
    fn line(&self) -> usize {
        self.toks
            .get(self.at)
            .or(self.toks.last())
            .map_or(1, |t| t.1)
    }

    fn err(&self, message: impl Into<String>) -> ParseError {
        ParseError::new(self.file, message).at(self.line())
    }

    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.at).map(|t| &t.0)
    }

    fn next(&mut self) -> Option<Tok> {
        let t = self.toks.get(self.at).map(|t| t.0.clone());
        self.at += 1;
        t
    }

    fn word(&mut self, what: &str) -> Result<String, ParseError> {
        match self.next() {
            Some(Tok::Word(w)) => Ok(w),
            _ => {
                self.at -= 1;
                Err(self.err(format!("expected {what}")))
            }
        }
    }

    /// Skip a balanced `open … close` group (an inline PROTO's interface or body).
    fn skip_group(&mut self, open: Tok, close: Tok) -> Result<(), ParseError> {
        let line = self.line();
        if self.next() != Some(open.clone()) {
            self.at -= 1;
            return Err(self.err("expected a bracket"));
        }
        let mut depth = 1;
        while depth > 0 {
            match self.next() {
                None => {
                    return Err(ParseError::new(
                        self.file,
                        "unbalanced braces: this group is never closed",
                    )
                    .at(line));
                }
                Some(t) if t == open => depth += 1,
                Some(t) if t == close => depth -= 1,
                Some(_) => {}
            }
        }
        Ok(())
    }

    fn world(&mut self) -> Result<Vec<Node>, ParseError> {
        let mut nodes = Vec::new();
        while let Some(t) = self.peek().cloned() {
            match t {
                Tok::Word(w) if w == "EXTERNPROTO" || w == "IMPORTABLE" => {
                    self.next();
                    if w == "IMPORTABLE" {
                        self.word("EXTERNPROTO")?;
                    }
                    match self.next() {
                        Some(Tok::Str(_)) => {}
                        _ => {
                            self.at -= 1;
                            return Err(self.err("EXTERNPROTO: expected its URL in quotes"));
                        }
                    }
                }
                Tok::Word(w) if w == "PROTO" => {
                    self.next();
                    let name = self.word("the PROTO's name")?;
                    self.skip_group(Tok::OpenList, Tok::CloseList)?;
                    self.skip_group(Tok::Open, Tok::Close)?;
                    self.skipped.push(format!("PROTO definition {name}"));
                }
                Tok::Close | Tok::CloseList => {
                    return Err(
                        self.err("unbalanced braces: a closing bracket without its opening one")
                    );
                }
                _ => nodes.push(self.node(0)?),
            }
        }
        Ok(nodes)
    }

    fn node(&mut self, depth: usize) -> Result<Node, ParseError> {
        if depth > self.limits.max_depth {
            return Err(self.err(format!(
                "nested deeper than {} levels",
                self.limits.max_depth
            )));
        }
        let mut first = self.word("a node")?;
        let mut def = None;
        if first == "USE" {
            let name = self.word("the DEF name after USE")?;
            let node = self.defs.get(&name).cloned().ok_or_else(|| {
                self.at -= 1;
                self.err(format!("USE of unknown DEF '{name}'"))
                    .field("USE")
            })?;
            self.nodes += count(&node);
            if self.nodes > self.limits.max_nodes {
                return Err(self.err(format!("more than {} nodes", self.limits.max_nodes)));
            }
            return Ok(node);
        }
        if first == "DEF" {
            def = Some(self.word("the DEF name")?);
            first = self.word("a node after DEF")?;
        }
        let line = self.line();
        if self.next() != Some(Tok::Open) {
            self.at -= 1;
            return Err(self.err(format!("'{first}': expected '{{' after a node's type")));
        }
        self.nodes += 1;
        if self.nodes > self.limits.max_nodes {
            return Err(self.err(format!("more than {} nodes", self.limits.max_nodes)));
        }
        let mut fields = Vec::new();
        loop {
            match self.peek().cloned() {
                None => {
                    return Err(ParseError::new(
                        self.file,
                        format!("unbalanced braces: '{first} {{' is never closed"),
                    )
                    .at(line));
                }
                Some(Tok::Close) => {
                    self.next();
                    break;
                }
                Some(Tok::Word(name)) => {
                    self.next();
                    let v = self.value(depth + 1)?;
                    fields.push((name, v));
                }
                Some(_) => return Err(self.err(format!("in '{first}': expected a field name"))),
            }
        }
        let node = Node {
            kind: first,
            def: def.clone(),
            fields,
            line,
        };
        if let Some(d) = def {
            self.defs.insert(d, node.clone());
        }
        Ok(node)
    }

    fn value(&mut self, depth: usize) -> Result<Value, ParseError> {
        if depth > self.limits.max_depth {
            return Err(self.err(format!(
                "nested deeper than {} levels",
                self.limits.max_depth
            )));
        }
        match self.peek().cloned() {
            Some(Tok::OpenList) => {
                let line = self.line();
                self.next();
                let mut items = Vec::new();
                loop {
                    match self.peek() {
                        None => {
                            return Err(ParseError::new(
                                self.file,
                                "unbalanced brackets: '[' is never closed",
                            )
                            .at(line));
                        }
                        Some(Tok::CloseList) => {
                            self.next();
                            break;
                        }
                        Some(Tok::Close) => {
                            return Err(self.err("unbalanced brackets: '}' inside '[ … ]'"));
                        }
                        _ => items.push(self.value(depth + 1)?),
                    }
                }
                Ok(Value::List(items))
            }
            Some(Tok::Word(w)) if w == "NULL" => {
                self.next();
                Ok(Value::Null)
            }
            Some(Tok::Word(w)) if w == "DEF" || w == "USE" => {
                Ok(Value::Node(Box::new(self.node(depth)?)))
            }
            Some(Tok::Word(w)) if w == "TRUE" || w == "FALSE" => {
                self.next();
                Ok(Value::Scalars(vec![Scalar::Num(if w == "TRUE" {
                    1.0
                } else {
                    0.0
                })]))
            }
            Some(Tok::Word(w)) => {
                if self.toks.get(self.at + 1).map(|t| &t.0) == Some(&Tok::Open) {
                    Ok(Value::Node(Box::new(self.node(depth)?)))
                } else {
                    Err(self.err(format!("unexpected word '{w}'")))
                }
            }
            Some(Tok::Num(_)) | Some(Tok::Str(_)) => {
                let mut s = Vec::new();
                while let Some(t) = self.peek() {
                    match t {
                        Tok::Num(v) => s.push(Scalar::Num(*v)),
                        Tok::Str(v) => s.push(Scalar::Str(v.clone())),
                        _ => break,
                    }
                    self.next();
                }
                Ok(Value::Scalars(s))
            }
            Some(Tok::Open) | Some(Tok::Close) | Some(Tok::CloseList) | None => {
                Err(self.err("unbalanced braces or a field without a value"))
            }
        }
    }
}

/// A node's placement in the world: rotation, then translation; scale applied first.
#[derive(Debug, Clone, Copy)]
struct Place {
    rotation: UnitQuaternion<f64>,
    translation: Vector3<f64>,
    scale: Vector3<f64>,
    /// No parent moves or turns this node (its own fields are the world's).
    identity: bool,
}

impl Place {
    fn root() -> Self {
        Self {
            rotation: UnitQuaternion::identity(),
            translation: Vector3::zeros(),
            scale: Vector3::new(1.0, 1.0, 1.0),
            identity: true,
        }
    }

    /// This place then a child's own translation, rotation and scale.
    fn then(&self, file: &str, node: &Node) -> Result<Self, ParseError> {
        let t = node.numbers::<3>(file, "translation")?.unwrap_or([0.0; 3]);
        let r = node.numbers::<4>(file, "rotation")?;
        let q = match r {
            Some([x, y, z, a]) => {
                let axis = Vector3::new(x, y, z);
                if axis.norm() < 1e-12 {
                    UnitQuaternion::identity()
                } else {
                    UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), a)
                }
            }
            None => UnitQuaternion::identity(),
        };
        let s = match node.get("scale") {
            Some(Value::Scalars(v)) if v.len() == 1 => {
                let k = node.numbers::<1>(file, "scale")?.unwrap_or([1.0])[0];
                Vector3::new(k, k, k)
            }
            Some(_) => Vector3::from(node.numbers::<3>(file, "scale")?.unwrap_or([1.0; 3])),
            None => Vector3::new(1.0, 1.0, 1.0),
        };
        let t = Vector3::from(t);
        Ok(Self {
            rotation: self.rotation * q,
            translation: self.translation + self.rotation * self.scale.component_mul(&t),
            scale: self.scale.component_mul(&s),
            identity: false,
        })
    }

    fn yaw(&self) -> f64 {
        let x = self.rotation * Vector3::x();
        x.y.atan2(x.x)
    }

    fn tilted(&self) -> bool {
        (self.rotation * Vector3::z()).z < 1.0 - 1e-6
    }
}

struct Reader<'a> {
    file: &'a str,
    arena: Option<Arena>,
    obstacles: Vec<Obstacle>,
    victims: Vec<Victim>,
    uav_start: Option<Pose3>,
    ugv_start: Option<Pose2>,
    skipped: Vec<String>,
}

fn label(node: &Node) -> String {
    match (node.def.as_deref(), node.text("name")) {
        (Some(d), _) => format!("{} {d}", node.kind),
        (None, Some(n)) => format!("{} '{n}'", node.kind),
        (None, None) => format!("{} at line {}", node.kind, node.line),
    }
}

impl Reader<'_> {
    fn skip(&mut self, what: String) {
        self.skipped.push(what);
    }

    fn add_box(&mut self, at: &Place, size: [f64; 3], name: Option<String>, who: &str) {
        if at.tilted() {
            self.skip(format!("the tilt of {who}"));
        }
        let size = [
            size[0] * at.scale.x.abs(),
            size[1] * at.scale.y.abs(),
            size[2] * at.scale.z.abs(),
        ];
        self.obstacles.push(Obstacle::Box(BoxObstacle {
            position: at.translation.into(),
            size,
            name,
            yaw: at.yaw(),
        }));
    }

    fn top(&mut self, node: &Node, parent: &Place) -> Result<(), ParseError> {
        let file = self.file;
        match node.kind.as_str() {
            "WorldInfo" => {
                if let Some(cs) = node.text("coordinateSystem")
                    && cs != "ENU"
                {
                    return Err(ParseError::new(
                        file,
                        format!(
                            "coordinateSystem \"{cs}\": only z-up ENU worlds are read; open and save the world in Webots R2022a or later, which converts it"
                        ),
                    )
                    .at(node.line)
                    .field("WorldInfo.coordinateSystem"));
                }
            }
            "RectangleArena" | "Floor" => {
                let at = parent.then(file, node)?;
                if self.arena.is_some() {
                    self.skip(format!("{} (a second floor)", label(node)));
                    return Ok(());
                }
                if at.tilted() || at.yaw().abs() > 1e-6 {
                    return Err(ParseError::new(
                        file,
                        "a turned floor is not supported: the arena's sides run along x and y",
                    )
                    .at(node.line)
                    .field(format!("{}.rotation", node.kind)));
                }
                let arena_kind = node.kind == "RectangleArena";
                let size = node
                    .numbers::<2>(file, if arena_kind { "floorSize" } else { "size" })?
                    .unwrap_or(if arena_kind { [1.0, 1.0] } else { [10.0, 10.0] });
                let wall_height = if arena_kind {
                    node.numbers::<1>(file, "wallHeight")?.unwrap_or([0.1])[0]
                } else {
                    0.1
                };
                let wall_thickness = if arena_kind {
                    node.numbers::<1>(file, "wallThickness")?.unwrap_or([0.01])[0]
                } else {
                    0.01
                };
                self.arena = Some(Arena {
                    center: [at.translation.x, at.translation.y],
                    size: [size[0] * at.scale.x, size[1] * at.scale.y],
                    wall_height,
                    wall_thickness,
                });
            }
            "Rock" => {
                let at = parent.then(file, node)?;
                if at.tilted() {
                    self.skip(format!("the tilt of {}", label(node)));
                }
                let scale = node.numbers::<1>(file, "scale")?.unwrap_or([1.0])[0];
                self.obstacles.push(Obstacle::Rock(Rock {
                    position: at.translation.into(),
                    scale,
                    yaw: at.yaw(),
                }));
            }
            "SolidBox" | "WoodenBox" => {
                let at = parent.then(file, node)?;
                let default = if node.kind == "SolidBox" {
                    [0.1; 3]
                } else {
                    [0.6; 3]
                };
                let size = node.numbers::<3>(file, "size")?.unwrap_or(default);
                let name = node.text("name").map(str::to_string).or(node.def.clone());
                self.add_box(
                    &Place {
                        scale: Vector3::new(1.0, 1.0, 1.0),
                        ..at
                    },
                    size,
                    name,
                    &label(node),
                );
            }
            "Wall" | "Window" => {
                // Apartment walls and windows stand on their origin: the box is above it.
                let at = parent.then(file, node)?;
                let size = node.numbers::<3>(file, "size")?.unwrap_or([1.0, 0.2, 2.4]);
                let up = at.rotation * Vector3::new(0.0, 0.0, 0.5 * size[2]);
                let centre = Place {
                    translation: at.translation + up,
                    scale: Vector3::new(1.0, 1.0, 1.0),
                    ..at
                };
                // Named as the importer names walls: layouts and views treat them as walls.
                let who = label(node);
                self.add_box(&centre, size, Some(super::WALL_BOX.to_string()), &who);
            }
            "RescueVictimFaceUp" | "RescueVictimSitting" | "Pedestrian" => {
                self.victim(node, parent)?
            }
            "Mavic2Pro" => {
                let at = parent.then(file, node)?;
                if self.uav_start.is_some() {
                    self.skip(format!("{} (a second drone)", label(node)));
                } else {
                    self.uav_start = Some(Pose3 {
                        position: at.translation.into(),
                        yaw: at.yaw(),
                    });
                }
            }
            k if GROUND_ROBOTS.contains(&k) => {
                let at = parent.then(file, node)?;
                if self.ugv_start.is_some() {
                    self.skip(format!("{} (a second ground robot)", label(node)));
                } else {
                    self.ugv_start = Some(Pose2 {
                        position: [at.translation.x, at.translation.y],
                        yaw: at.yaw(),
                    });
                }
            }
            "Transform" | "Pose" | "Group" => {
                let at = parent.then(file, node)?;
                for c in node.children() {
                    self.top(c, &at)?;
                }
            }
            "Solid" => {
                let at = parent.then(file, node)?;
                let before = self.obstacles.len();
                self.shapes(node, &at, &label(node))?;
                if self.obstacles.len() == before {
                    self.skip(format!("{} (no Box or Cylinder shape)", label(node)));
                }
            }
            _ => self.skip(node.kind.clone()),
        }
        Ok(())
    }

    /// The Box and Cylinder shapes among a Solid's children, through Transform/Pose/Group.
    fn shapes(&mut self, node: &Node, at: &Place, who: &str) -> Result<(), ParseError> {
        let file = self.file;
        for c in node.children() {
            match c.kind.as_str() {
                "Shape" => {
                    let geometry = match c.get("geometry") {
                        Some(Value::Node(g)) => g,
                        _ => continue,
                    };
                    let name = Some(who.to_string());
                    match geometry.kind.as_str() {
                        "Box" => {
                            let size = geometry.numbers::<3>(file, "size")?.unwrap_or([2.0; 3]);
                            self.add_box(at, size, name, who);
                        }
                        "Cylinder" => {
                            let h = geometry.numbers::<1>(file, "height")?.unwrap_or([2.0])[0];
                            let r = geometry.numbers::<1>(file, "radius")?.unwrap_or([1.0])[0];
                            self.add_box(at, [2.0 * r, 2.0 * r, h], name, who);
                        }
                        other => self.skip(format!("{other} in {who}")),
                    }
                }
                "Transform" | "Pose" | "Group" | "Solid" => {
                    let inner = at.then(file, c)?;
                    self.shapes(c, &inner, who)?;
                }
                other => self.skip(format!("{other} in {who}")),
            }
        }
        Ok(())
    }

    fn victim(&mut self, node: &Node, parent: &Place) -> Result<(), ParseError> {
        let file = self.file;
        let at = parent.then(file, node)?;
        let posture = if node.kind == "RescueVictimFaceUp" {
            Posture::FaceUp
        } else {
            Posture::Sitting
        };
        let rotation = match (parent.identity, node.numbers::<4>(file, "rotation")?) {
            (true, Some([x, y, z, a])) if (x * x + y * y + z * z) > 1e-18 => AxisAngle {
                axis: [x, y, z],
                angle: a,
            },
            _ => match at.rotation.axis_angle() {
                Some((axis, angle)) => AxisAngle {
                    axis: axis.into_inner().into(),
                    angle,
                },
                None => AxisAngle {
                    axis: [0.0, 0.0, 1.0],
                    angle: 0.0,
                },
            },
        };
        let scale = match node.get("scale") {
            Some(Value::Scalars(v)) if v.len() == 1 => {
                node.numbers::<1>(file, "scale")?.unwrap_or([1.0])[0]
            }
            Some(_) => node.numbers::<3>(file, "scale")?.unwrap_or([1.0; 3])[0],
            None => 1.0,
        } * parent.scale.x;
        let default_shirt = if node.kind == "Pedestrian" {
            [0.25, 0.55, 0.2]
        } else {
            [0.0, 0.8, 0.0]
        };
        let shirt_color = node
            .numbers::<3>(file, "shirtColor")?
            .unwrap_or(default_shirt);
        let id = node
            .def
            .clone()
            .or_else(|| node.text("name").map(str::to_string))
            .unwrap_or_else(|| format!("victim{}", self.victims.len() + 1));
        let mut position: [f64; 3] = at.translation.into();
        if node.kind == "Pedestrian" {
            // A pedestrian's origin is its waist; the victim lies on the floor below it.
            position[2] = 0.0;
        }
        self.victims.push(Victim {
            id,
            posture,
            position,
            rotation,
            scale,
            shirt_color,
        });
        Ok(())
    }
}

/// The Webots release of a world's header (`#VRML_SIM R2025a utf8` → 2025), refusing the
/// Y-up releases before R2022a in words.
fn check_header(file: &str, text: &str) -> Result<(), ParseError> {
    let first = text.lines().next().unwrap_or("");
    let release = first
        .strip_prefix("#VRML_SIM ")
        .and_then(|r| r.split_whitespace().next())
        .ok_or_else(|| {
            ParseError::new(
                file,
                "not a Webots world: the first line must be '#VRML_SIM R20xxx utf8'",
            )
            .at(1)
            .field("header")
        })?;
    let year: Option<u32> = release
        .strip_prefix('R')
        .and_then(|r| r.get(..4))
        .and_then(|y| y.parse().ok());
    match year {
        Some(y) if y >= 2022 => Ok(()),
        Some(_) => Err(ParseError::new(
            file,
            format!(
                "{release} worlds are y-up (NUE): open and save the world in Webots R2022a or later, which converts it to z-up, then import it"
            ),
        )
        .at(1)
        .field("header")),
        None => Err(ParseError::new(file, format!("'{release}' is not a Webots release such as R2025a"))
            .at(1)
            .field("header")),
    }
}

/// Parse a `.wbt` world (module docs).
pub fn parse(file: &str, bytes: &[u8], limits: &Limits) -> Result<Site, ParseError> {
    if bytes.len() > limits.max_bytes {
        return Err(ParseError::new(
            file,
            format!("too large: {} bytes", bytes.len()),
        ));
    }
    let text = std::str::from_utf8(bytes)
        .map_err(|e| ParseError::new(file, format!("not UTF-8 text: {e}")))?;
    check_header(file, text)?;
    let mut p = Parser {
        file,
        toks: tokenize(file, text)?,
        at: 0,
        defs: HashMap::new(),
        nodes: 0,
        limits,
        skipped: Vec::new(),
    };
    let nodes = p.world()?;
    let mut r = Reader {
        file,
        arena: None,
        obstacles: Vec::new(),
        victims: Vec::new(),
        uav_start: None,
        ugv_start: None,
        skipped: std::mem::take(&mut p.skipped),
    };
    let root = Place::root();
    for n in &nodes {
        r.top(n, &root)?;
    }
    let arena = r.arena.ok_or_else(|| {
        ParseError::new(
            file,
            "a world with no floor: expected a RectangleArena or a Floor",
        )
        .field("RectangleArena")
    })?;
    // Obstacles whose centre is off the floor are outside the arena: skipped and named.
    let (obstacles, outside): (Vec<Obstacle>, Vec<Obstacle>) =
        std::mem::take(&mut r.obstacles).into_iter().partition(|o| {
            let p = match o {
                Obstacle::Rock(k) => k.position,
                Obstacle::Box(b) => b.position,
            };
            arena.contains([p[0], p[1]])
        });
    for o in outside {
        let what = match o {
            Obstacle::Rock(_) => "Rock".to_string(),
            Obstacle::Box(b) => b.name.unwrap_or_else(|| "a box".into()),
        };
        r.skipped.push(format!("{what} (outside the floor)"));
    }
    Ok(Site {
        format: SiteFormat::Webots,
        file: file.to_string(),
        floor: Floor::Solids { arena, obstacles },
        victims: r.victims,
        uav_start: r.uav_start,
        ugv_start: r.ugv_start,
        skipped: summarise(r.skipped),
    })
}

/// The skipped list with repeats counted: `["Viewpoint", "DirectionalLight (×2)"]`.
fn summarise(items: Vec<String>) -> Vec<String> {
    let mut out: Vec<(String, usize)> = Vec::new();
    for s in items {
        match out.iter_mut().find(|(t, _)| *t == s) {
            Some((_, n)) => *n += 1,
            None => out.push((s, 1)),
        }
    }
    out.into_iter()
        .map(|(s, n)| if n > 1 { format!("{s} (×{n})") } else { s })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world(body: &str) -> String {
        format!("#VRML_SIM R2025a utf8\nRectangleArena {{ floorSize 4 4 wallHeight 0.6 }}\n{body}")
    }

    fn site(body: &str) -> Result<Site, ParseError> {
        parse("w.wbt", world(body).as_bytes(), &Limits::default())
    }

    #[test]
    fn nested_solids_def_use_and_cylinders() {
        let s = site(
            "DEF crate Solid { translation 1 0 0 rotation 0 0 1 1.5707963267948966 children [ Pose { translation 0 0 0.5 children [ Shape { geometry Box { size 1 2 1 } } ] } Shape { geometry Cylinder { radius 0.1 height 0.4 } } Shape { geometry Sphere { } } ] }\n\
             Transform { translation 0 1 0 children [ USE crate ] }\nWoodenBox { }\nDirectionalLight { }\nDirectionalLight { }",
        )
        .unwrap();
        let Floor::Solids { obstacles, .. } = &s.floor else {
            panic!()
        };
        let boxes: Vec<&BoxObstacle> = obstacles
            .iter()
            .filter_map(|o| match o {
                Obstacle::Box(b) => Some(b),
                Obstacle::Rock(_) => None,
            })
            .collect();
        assert_eq!(boxes.len(), 5, "{boxes:?}");
        assert!(
            (boxes[0].position[0] - 1.0).abs() < 1e-12
                && (boxes[0].position[2] - 0.5).abs() < 1e-12
        );
        assert!((boxes[0].yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(boxes[1].size, [0.2, 0.2, 0.4]);
        // USE inside a Transform moves the copy
        assert!((boxes[2].position[1] - 1.0).abs() < 1e-12);
        assert_eq!(boxes[4].size, [0.6, 0.6, 0.6]);
        assert!(
            s.skipped.contains(&"DirectionalLight (×2)".to_string()),
            "{:?}",
            s.skipped
        );
        assert!(
            s.skipped
                .iter()
                .any(|k| k.starts_with("Sphere in Solid crate")),
            "{:?}",
            s.skipped
        );
    }

    #[test]
    fn bad_worlds_are_refused_in_words() {
        let e = site("Solid { children [ Shape { geometry Box { } } ]").unwrap_err();
        assert!(e.message.contains("unbalanced"), "{e}");
        let e = site("Solid { children [ USE nothing ] }").unwrap_err();
        assert!(e.message.contains("unknown DEF 'nothing'"), "{e}");
        assert_eq!(e.line, Some(3));
        let e = parse(
            "w.wbt",
            b"#VRML_SIM R2021b utf8\nWorldInfo { }",
            &Limits::default(),
        )
        .unwrap_err();
        assert!(e.message.contains("NUE"), "{e}");
        let e = parse(
            "w.wbt",
            b"#VRML_SIM R2023b utf8\nWorldInfo { coordinateSystem \"NUE\" }",
            &Limits::default(),
        )
        .unwrap_err();
        assert_eq!(e.field.as_deref(), Some("WorldInfo.coordinateSystem"));
        let e = parse(
            "w.wbt",
            b"#VRML_SIM R2023b utf8\nRock { }",
            &Limits::default(),
        )
        .unwrap_err();
        assert!(e.message.contains("no floor"), "{e}");
        let e = site("Rock { translation 1 2 }").unwrap_err();
        assert_eq!(e.field.as_deref(), Some("Rock.translation"));
        assert!(site("}").is_err());
        // a DEF that uses itself through a chain stays within the node limit
        let mut bomb = String::from("DEF a0 Group { }\n");
        for k in 1..40 {
            bomb.push_str(&format!(
                "DEF a{k} Group {{ children [ USE a{} USE a{} ] }}\n",
                k - 1,
                k - 1
            ));
        }
        let e = site(&bomb).unwrap_err();
        assert!(e.message.contains("nodes"), "{e}");
    }
}
