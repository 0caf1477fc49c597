//! Behaviour checker for speed work on the explorer: runs whole missions (one and four
//! explorers, both built-in scenarios, seeds 0–2, noise off / on / on with field noise,
//! and `visit: after_search`) and prints a SHA-256 of each result, its frames and events,
//! and the explorers' belief (sampled every 500 steps and at the end). Any optimisation
//! must leave every line identical:
//! `cargo run --release -p sim-core --example explorer_hash > hashes.txt`.

use sha2::{Digest, Sha256};
use sim_core::scenario::builtin;
use sim_core::{ExplorerVisit, FieldNoise, MissionOptions, Team};

fn mission_hash(scenario: &str, o: &MissionOptions) -> (String, u64) {
    let s = builtin(scenario).unwrap();
    let mut m = sim_core::Mission::new(&s, o).unwrap();
    let mut h = Sha256::new();
    let mut steps = 0u64;
    let snap = |m: &sim_core::Mission, h: &mut Sha256| {
        for i in 0..o.team.ugvs as usize {
            if let Some(sn) = m.explorer_snapshot(i) {
                h.update(format!("{sn:?}").as_bytes());
            }
        }
    };
    while m.step() {
        steps += 1;
        if steps.is_multiple_of(500) {
            snap(&m, &mut h);
        }
    }
    snap(&m, &mut h);
    // The result without its `options`: they are the inputs, and a new option's field
    // must not read as changed behaviour.
    let mut r = serde_json::to_value(m.result()).unwrap();
    r.as_object_mut().unwrap().remove("options");
    h.update(serde_json::to_string(&r).unwrap().as_bytes());
    h.update(serde_json::to_string(m.frames()).unwrap().as_bytes());
    h.update(serde_json::to_string(m.events()).unwrap().as_bytes());
    let d = h.finalize();
    (d.iter().map(|b| format!("{b:02x}")).collect(), steps)
}

fn main() {
    let mut cases = Vec::new();
    for team in [Team::EXPLORER_UGV, Team::explorer(4)] {
        for scenario in ["scenario-1", "scenario-2"] {
            for seed in 0..3u64 {
                for variant in ["quiet", "noise", "field_noise", "after_search"] {
                    let mut o = MissionOptions {
                        team,
                        seed,
                        ..MissionOptions::default()
                    };
                    match variant {
                        "noise" => o.noise = true,
                        "field_noise" => {
                            o.noise = true;
                            o.field_noise = FieldNoise::ALL;
                        }
                        "after_search" => {
                            o.noise = true;
                            o.explorer.visit = ExplorerVisit::AfterSearch;
                        }
                        _ => {}
                    }
                    cases.push((
                        format!("{team} {scenario} seed {seed} {variant}"),
                        scenario,
                        o,
                    ));
                }
            }
        }
    }
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let out = std::sync::Mutex::new(vec![None; cases.len()]);
    std::thread::scope(|sc| {
        for _ in 0..threads {
            sc.spawn(|| {
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some((_, scenario, o)) = cases.get(k) else {
                        break;
                    };
                    let r = mission_hash(scenario, o);
                    out.lock().unwrap()[k] = Some(r);
                }
            });
        }
    });
    for ((name, _, _), r) in cases.iter().zip(out.into_inner().unwrap()) {
        let (hash, steps) = r.unwrap();
        println!("{name}: steps {steps} {hash}");
    }
}
