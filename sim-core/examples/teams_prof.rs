use sim_core::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let team: Team = args
        .get(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(Team::new(4, 4));
    let s = scenario::builtin("scenario-1").unwrap();
    let o = MissionOptions {
        team,
        seed: 1,
        noise: true,
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let mut m = Mission::new(&s, &o).unwrap();
    let setup = t0.elapsed().as_secs_f64();
    let t1 = std::time::Instant::now();
    let mut n = 0;
    while m.step() {
        n += 1;
    }
    let w = t1.elapsed().as_secs_f64();
    let r = m.result();
    println!(
        "{team}: setup {:.1} ms, {} steps {:.1} s sim in {:.1} ms → {:.0}× (with setup {:.0}×)",
        setup * 1e3,
        n,
        r.sim_time_s,
        w * 1e3,
        r.sim_time_s / w,
        r.sim_time_s / (w + setup)
    );
}
