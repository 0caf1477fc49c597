//! Site scale (issue #37): a generated 64 × 64 m site with 2,000 rocks gives the same
//! result, frames and events for the same seed (every team), a run without frames the
//! same result as one with them, and a long explorer mission on a large floor records its
//! grid as key frames and patches whose size is bounded per simulated second (a recording
//! that kept every grid whole would be many times larger, and fails the bound).
use sim_core::mission::{LARGE_GRID_EVERY, PATCH_MAX_TILES, TILE, keyframe_every};
use sim_core::scenario::{self, Arena, GeneratorParams};
use sim_core::{Mission, MissionOptions, Team};

fn site(side: f64, rocks: usize, victims: usize, seed: u64) -> sim_core::Scenario {
    scenario::generate(&GeneratorParams {
        seed,
        rocks,
        victims,
        arena: Arena {
            center: [side / 2.0, side / 2.0],
            size: [side, side],
            ..GeneratorParams::default().arena
        },
    })
}

#[test]
fn a_64_m_site_is_deterministic_for_every_team() {
    let s = site(64.0, 2000, 4, 1);
    assert_eq!(s.rocks().count(), 2000);
    for (team, limit) in [
        (Team::UAV_UGV, 120.0),
        (Team::EXPLORER_UGV, 40.0),
        (Team::SLAM_UGV, 40.0),
    ] {
        let o = MissionOptions {
            team,
            seed: 5,
            noise: true,
            time_limit_s: limit,
            ..Default::default()
        };
        let go = || {
            let mut m = Mission::new(&s, &o).unwrap();
            while m.step() {}
            (m.result(), m.frames().to_vec(), m.events().to_vec())
        };
        let (a, b) = (go(), go());
        assert_eq!(a.0, b.0, "{team}: results");
        assert!(a.1 == b.1, "{team}: frames differ");
        assert_eq!(a.2, b.2, "{team}: events");
        assert!(
            a.0.ugv_path_m + a.0.uav_path_m > 0.5,
            "{team}: the robots moved"
        );
        // A run for its result alone records nothing and gives the same result.
        assert_eq!(sim_core::run(&s, &o).unwrap(), a.0, "{team}: run()");
    }
}

#[test]
fn a_long_explorer_mission_records_a_bounded_grid() {
    // 10 × 10 m: the explorer's map is 200 × 200 cells at its default 0.05 m, a large grid.
    let s = site(10.0, 30, 3, 2);
    let o = MissionOptions {
        team: Team::EXPLORER_UGV,
        seed: 1,
        time_limit_s: 600.0,
        ..Default::default()
    };
    let mut m = Mission::new(&s, &o).unwrap();
    let (mut frames, mut cells, mut keys, mut patches, mut n) = (0u64, 0u64, 0u64, 0u64, 0);
    let mut rebuilt: Option<sim_core::mission::GridFrame> = None;
    // Taken a chunk at a time, as a worker does; the rebuilt grid is checked at the end.
    let mut take = |m: &mut Mission| {
        for f in m.take_frames() {
            frames += 1;
            let Some(g) = f.grid else { continue };
            n = g.n;
            cells += (g.cells.len() + g.tiles.iter().map(|t| t.cells.len()).sum::<usize>()) as u64;
            if g.patch {
                patches += 1;
                assert!(g.tiles.len() <= PATCH_MAX_TILES);
            } else {
                keys += 1;
            }
            rebuilt
                .get_or_insert_with(|| sim_core::mission::GridFrame::unknown_like(&g))
                .apply(&g);
        }
    };
    while m.step() {
        if m.frames().len() >= 500 {
            take(&mut m);
        }
    }
    take(&mut m);
    assert_eq!(n, 200);
    let whole = (n * n) as u64;
    let grid_frames = frames.div_ceil(LARGE_GRID_EVERY);
    assert_eq!(keys + patches, grid_frames);
    assert_eq!(keys, grid_frames.div_ceil(keyframe_every(whole)));
    // The bound: key frames whole, every other grid frame at most PATCH_MAX_TILES tiles.
    let bound = keys * whole + patches * (PATCH_MAX_TILES * TILE * TILE) as u64;
    assert!(cells <= bound, "{cells} cells recorded, bound {bound}");
    // Every 10th frame's grid whole (the recording before issue #37) is over 5× as much.
    let every_grid_whole = frames.div_ceil(10) * whole;
    assert!(
        cells * 5 < every_grid_whole,
        "{cells} cells recorded vs {every_grid_whole} whole"
    );
    let r = m.result();
    assert!(r.sim_time_s > 100.0, "{r:?}");
    // The grid rebuilt from the patches has the map: free and occupied cells, some seen.
    let g = rebuilt.unwrap();
    assert_eq!(g.cells.len(), n * n);
    assert!(g.cells.iter().filter(|&&c| c >= 0.0).count() > 1000);
    let seen = &g.explorer.as_ref().unwrap().seen;
    assert!(seen.iter().filter(|&&v| v != 0).count() > 1000);
}
