//! Validation of a scenario: every field checked once, the first bad one named by its
//! JSON path (docs/model.md §7).

use super::*;

/// Accumulates the first error while validating.
fn check(ok: bool, field: impl FnOnce() -> String, message: &str) -> Result<(), ScenarioError> {
    if ok {
        Ok(())
    } else {
        Err(ScenarioError::new(field(), message))
    }
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn positive_size(v: &[f64], max: f64) -> bool {
    v.iter().all(|&x| x.is_finite() && x > 0.0 && x <= max)
}

impl Scenario {
    /// Check everything the world and the controllers rely on; the first problem found is
    /// returned with its JSON path (`arena.size`, `obstacles[3].scale`,
    /// `victims[2].position`, …).
    ///
    /// Rejected: NaN or ±∞ anywhere; sizes and scales ≤ 0 (or absurdly large: an arena
    /// side over 200 m, an object size over 100); more than 50,000 objects (obstacles + victims) or
    /// 10,000 waypoints; an empty or over-long name; empty, over-long or duplicate victim
    /// ids; shirt colour channels outside [0, 1]; a zero rotation axis; start poses,
    /// waypoints, obstacle centres and victims off the floor (the floor rectangle, edges
    /// included; altitudes in (0, 100] m, the UAV start's z in [0, 100]); an empty
    /// waypoint list (omit it to have it generated); a victim whose ground position lies
    /// inside a rock's plan footprint (0.133 × 0.111 m × scale, yaw-rotated), or whose
    /// origin lies inside a box's volume (the same for the UGV start, at its body's
    /// height) (a victim under the floating take-off pad is
    /// fine: the UGV passes beneath it).
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let name = self.name.trim();
        check(!name.is_empty(), || "name".into(), "must not be empty")?;
        check(
            self.name.chars().count() <= MAX_NAME_LEN,
            || "name".into(),
            "too long (at most 100 characters)",
        )?;
        check(
            self.description.chars().count() <= MAX_DESCRIPTION_LEN,
            || "description".into(),
            "too long (at most 10000 characters)",
        )?;

        let a = &self.arena;
        check(
            finite(&a.center),
            || "arena.center".into(),
            "must be finite",
        )?;
        check(
            positive_size(&a.size, MAX_ARENA_SIDE),
            || "arena.size".into(),
            "each side must be a finite number > 0 and at most 200 m",
        )?;
        check(
            positive_size(&[a.wall_height], MAX_OBJECT_SIZE),
            || "arena.wall_height".into(),
            "must be a finite number > 0",
        )?;
        check(
            positive_size(&[a.wall_thickness], MAX_OBJECT_SIZE),
            || "arena.wall_thickness".into(),
            "must be a finite number > 0",
        )?;

        let objects = self.obstacles.len() + self.victims.len();
        check(
            objects <= MAX_OBJECTS,
            || {
                if self.obstacles.len() >= self.victims.len() {
                    "obstacles".into()
                } else {
                    "victims".into()
                }
            },
            "too many objects: obstacles + victims must be at most 50000",
        )?;
        check(
            self.victims.len() <= MAX_VICTIMS,
            || "victims".into(),
            "too many victims: at most 1000",
        )?;

        let on_floor = |p: [f64; 2]| a.contains(p);
        let check_uav = |u: &Pose3, at: &str| -> Result<(), ScenarioError> {
            check(
                finite(&u.position),
                || format!("{at}.position"),
                "must be finite",
            )?;
            check(
                on_floor([u.position[0], u.position[1]])
                    && (0.0..=MAX_ALTITUDE).contains(&u.position[2]),
                || format!("{at}.position"),
                "outside the arena (x, y on the floor, z in [0, 100])",
            )?;
            check(u.yaw.is_finite(), || format!("{at}.yaw"), "must be finite")
        };
        let check_ugv = |g: &Pose2, at: &str| -> Result<(), ScenarioError> {
            check(
                finite(&g.position),
                || format!("{at}.position"),
                "must be finite",
            )?;
            check(
                on_floor(g.position),
                || format!("{at}.position"),
                "outside the arena floor",
            )?;
            check(g.yaw.is_finite(), || format!("{at}.yaw"), "must be finite")?;
            for (k, o) in self.obstacles.iter().enumerate() {
                let inside = match o {
                    Obstacle::Rock(r) => in_rock_footprint(r, g.position),
                    Obstacle::Box(b) => {
                        in_box(b, [g.position[0], g.position[1], UGV_BODY_CENTRE_Z])
                    }
                };
                if inside {
                    return Err(ScenarioError::new(
                        format!("{at}.position"),
                        format!("inside obstacles[{k}]"),
                    ));
                }
            }
            Ok(())
        };
        check_uav(&self.uav_start, "uav_start")?;
        check_ugv(&self.ugv_start, "ugv_start")?;
        check(
            self.uav_starts.len() < usize::from(MAX_UAVS)
                && self.ugv_starts.len() < usize::from(MAX_UGVS),
            || {
                if self.uav_starts.len() >= usize::from(MAX_UAVS) {
                    "uav_starts".into()
                } else {
                    "ugv_starts".into()
                }
            },
            "at most 3 further start poses (a team has at most 4 robots of a kind)",
        )?;
        for (i, u) in self.uav_starts.iter().enumerate() {
            check_uav(u, &format!("uav_starts[{i}]"))?;
        }
        for (i, g) in self.ugv_starts.iter().enumerate() {
            check_ugv(g, &format!("ugv_starts[{i}]"))?;
        }

        if let Some(wps) = &self.uav_waypoints {
            check(
                !wps.is_empty(),
                || "uav_waypoints".into(),
                "must not be empty (omit it to generate one)",
            )?;
            check(
                wps.len() <= MAX_WAYPOINTS,
                || "uav_waypoints".into(),
                "too many waypoints (at most 10000)",
            )?;
            for (i, w) in wps.iter().enumerate() {
                let field = || format!("uav_waypoints[{i}]");
                check(finite(w), field, "must be finite")?;
                check(
                    on_floor([w[0], w[1]]) && w[2] > 0.0 && w[2] <= MAX_ALTITUDE,
                    field,
                    "outside the arena (x, y on the floor, altitude in (0, 100])",
                )?;
            }
        }
        if let Some(wps) = &self.ugv_scan_waypoints {
            check(
                !wps.is_empty(),
                || "ugv_scan_waypoints".into(),
                "must not be empty (omit it to generate one)",
            )?;
            check(
                wps.len() <= MAX_WAYPOINTS,
                || "ugv_scan_waypoints".into(),
                "too many waypoints (at most 10000)",
            )?;
            for (i, w) in wps.iter().enumerate() {
                let field = || format!("ugv_scan_waypoints[{i}]");
                check(finite(w), field, "must be finite")?;
                check(on_floor(*w), field, "outside the arena floor")?;
            }
        }

        for (i, o) in self.obstacles.iter().enumerate() {
            match o {
                Obstacle::Rock(r) => {
                    check(
                        finite(&r.position),
                        || format!("obstacles[{i}].position"),
                        "must be finite",
                    )?;
                    check(
                        on_floor([r.position[0], r.position[1]]),
                        || format!("obstacles[{i}].position"),
                        "outside the arena floor",
                    )?;
                    check(
                        positive_size(&[r.scale], MAX_OBJECT_SIZE) && r.scale >= MIN_ROCK_SCALE,
                        || format!("obstacles[{i}].scale"),
                        "must be a finite number from 0.01 to 100",
                    )?;
                    check(
                        r.yaw.is_finite(),
                        || format!("obstacles[{i}].yaw"),
                        "must be finite",
                    )?;
                }
                Obstacle::Box(b) => {
                    check(
                        finite(&b.position),
                        || format!("obstacles[{i}].position"),
                        "must be finite",
                    )?;
                    check(
                        on_floor([b.position[0], b.position[1]]),
                        || format!("obstacles[{i}].position"),
                        "outside the arena floor",
                    )?;
                    check(
                        positive_size(&b.size, MAX_OBJECT_SIZE),
                        || format!("obstacles[{i}].size"),
                        "each side must be a finite number > 0 and at most 100",
                    )?;
                    check(
                        b.yaw.is_finite(),
                        || format!("obstacles[{i}].yaw"),
                        "must be finite",
                    )?;
                    check(
                        b.name
                            .as_ref()
                            .is_none_or(|n| n.chars().count() <= MAX_NAME_LEN),
                        || format!("obstacles[{i}].name"),
                        "too long (at most 100 characters)",
                    )?;
                }
            }
        }

        for (i, v) in self.victims.iter().enumerate() {
            check(
                !v.id.trim().is_empty(),
                || format!("victims[{i}].id"),
                "must not be empty",
            )?;
            check(
                v.id.chars().count() <= MAX_NAME_LEN,
                || format!("victims[{i}].id"),
                "too long (at most 100 characters)",
            )?;
            if let Some(j) = self.victims[..i].iter().position(|w| w.id == v.id) {
                return Err(ScenarioError::new(
                    format!("victims[{i}].id"),
                    format!("duplicate id '{}' (also victims[{j}].id)", v.id),
                ));
            }
            check(
                finite(&v.position),
                || format!("victims[{i}].position"),
                "must be finite",
            )?;
            let ground = [v.position[0], v.position[1]];
            check(
                on_floor(ground),
                || format!("victims[{i}].position"),
                "outside the arena floor",
            )?;
            check(
                finite(&v.rotation.axis),
                || format!("victims[{i}].rotation.axis"),
                "must be finite",
            )?;
            let norm = v.rotation.axis.iter().map(|c| c * c).sum::<f64>().sqrt();
            check(
                norm > 1e-9,
                || format!("victims[{i}].rotation.axis"),
                "must not be the zero vector",
            )?;
            check(
                v.rotation.angle.is_finite(),
                || format!("victims[{i}].rotation.angle"),
                "must be finite",
            )?;
            check(
                positive_size(&[v.scale], MAX_OBJECT_SIZE),
                || format!("victims[{i}].scale"),
                "must be a finite number > 0 and at most 100",
            )?;
            check(
                v.shirt_color.iter().all(|c| (0.0..=1.0).contains(c)),
                || format!("victims[{i}].shirt_color"),
                "each channel must be in [0, 1]",
            )?;
            for (k, o) in self.obstacles.iter().enumerate() {
                let inside = match o {
                    Obstacle::Rock(r) => in_rock_footprint(r, ground),
                    Obstacle::Box(b) => in_box(b, v.position),
                };
                if inside {
                    return Err(ScenarioError::new(
                        format!("victims[{i}].position"),
                        format!("inside obstacles[{k}]"),
                    ));
                }
            }
        }
        Ok(())
    }
}
