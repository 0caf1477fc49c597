//! A profiling load for the explorer: the `sar bench` explorer cases on both built-in
//! scenarios, repeated: `perf record -g target/release/examples/explorer_prof [reps] [4]`
//! (a second argument `1` or `4`: only that team size).

use sim_core::scenario::builtin;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let reps: usize = args.get(1).map_or(3, |s| s.parse().unwrap());
    let only: Option<u8> = args.get(2).map(|s| s.parse().unwrap());
    let cases: Vec<_> = sim_core::explorer_benchmark_cases()
        .into_iter()
        .filter(|o| only.is_none_or(|n| o.team.ugvs == n))
        .collect();
    let t0 = std::time::Instant::now();
    let mut steps = 0;
    for _ in 0..reps {
        for name in ["scenario-1", "scenario-2"] {
            let s = builtin(name).unwrap();
            for o in &cases {
                steps += sim_core::run(&s, o).unwrap().steps;
            }
        }
    }
    let el = t0.elapsed().as_secs_f64();
    println!(
        "{steps} steps in {el:.2} s: {:.2} µs/step",
        el * 1e6 / steps as f64
    );
}
