//! The reference rock mesh (Webots `Rock.proto`, type regular, scale 1) that recordings
//! draw every rock with: a copy of `shared/data/rock-mesh.json`, embedded in the binary.
//!
//! Metres, z up, centred on the rock's bounding box like sim-core's rock collider
//! (`sim_core::scenario::rock_points`), so a rock is drawn by scaling it by the scenario's
//! `scale`, turning it by `yaw` about z and moving it to `position`.

use std::sync::OnceLock;

use serde::Deserialize;

/// A triangle mesh.
#[derive(Debug, Deserialize)]
pub struct RockMesh {
    /// Vertices at scale 1, m.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

impl RockMesh {
    /// The reference mesh, parsed on first use.
    pub fn reference() -> &'static RockMesh {
        static MESH: OnceLock<RockMesh> = OnceLock::new();
        MESH.get_or_init(|| {
            serde_json::from_str(include_str!("rock-mesh.json"))
                .expect("the embedded rock mesh is valid JSON")
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mesh spans the rock's documented size (SPEC §2) to within 2 mm, and every
    /// triangle indexes an existing vertex.
    #[test]
    fn the_reference_mesh_has_the_rock_size() {
        let m = RockMesh::reference();
        assert_eq!((m.vertices.len(), m.triangles.len()), (21, 38));
        let span = |k: usize| {
            let (lo, hi) = m
                .vertices
                .iter()
                .fold((f64::MAX, f64::MIN), |(l, h), p| (l.min(p[k]), h.max(p[k])));
            hi - lo
        };
        let size = [
            sim_core::scenario::ROCK_FOOTPRINT[0],
            sim_core::scenario::ROCK_FOOTPRINT[1],
            sim_core::scenario::ROCK_HEIGHT,
        ];
        for (k, want) in size.into_iter().enumerate() {
            assert!((span(k) - want).abs() < 2e-3, "axis {k}: {}", span(k));
        }
        assert!(
            m.triangles
                .iter()
                .flatten()
                .all(|&i| (i as usize) < m.vertices.len())
        );
    }
}
