//! The service answers `GET /healthz` with 200 and unknown routes with 404.
use sar_e2e::spawn_app;

#[tokio::test]
async fn healthz_is_ok_and_unknown_route_is_404() {
    let app = spawn_app().await;
    let ok = reqwest::get(app.url("/healthz")).await.unwrap();
    assert_eq!(ok.status(), 200);
    assert_eq!(ok.text().await.unwrap(), "ok");
    let missing = reqwest::get(app.url("/no-such-route")).await.unwrap();
    assert_eq!(missing.status(), 404);
}

/// The benchmarks' open-loop load generator gets an answer to every scheduled request
/// and tells 200s from other statuses (latencies are printed by the benchmark only).
#[tokio::test(flavor = "multi_thread")]
async fn open_loop_generator_counts_every_answer() {
    use sar_e2e::open_loop;
    use std::time::Duration;
    let app = spawn_app().await;
    let addr = app.addr;
    let ok = tokio::task::spawn_blocking(move || {
        open_loop::run(addr, "/healthz", 400.0, Duration::from_millis(500), 4)
    })
    .await
    .unwrap()
    .unwrap();
    assert_eq!(ok.scheduled, 200);
    assert_eq!((ok.ok, ok.not_ok), (200, 0));
    assert_eq!(ok.from_schedule_us.len(), 200);
    assert!(ok.scheduled_ms(0.5) >= ok.sent_ms(0.5) - 1e-9);
    assert!(ok.from_schedule_us.windows(2).all(|w| w[0] <= w[1]));
    let missing = tokio::task::spawn_blocking(move || {
        open_loop::run(addr, "/no-such-route", 100.0, Duration::from_millis(200), 2)
    })
    .await
    .unwrap()
    .unwrap();
    assert_eq!((missing.ok, missing.not_ok), (0, 20));
    let remote: std::net::SocketAddr = "192.0.2.1:80".parse().unwrap();
    assert!(open_loop::run(remote, "/", 1.0, Duration::from_millis(10), 1).is_err());
}
