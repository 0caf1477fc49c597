//! The lease sweeper every node runs: claims whose lease expired go back to the queue,
//! or are failed after `max_attempts` lost leases; the node's own heartbeat is renewed
//! and nodes silent for long are forgotten.
//!
//! Idempotent and safe on any number of nodes at once: each sweep is one statement over
//! rows locked with `SKIP LOCKED`, its condition (`lease_expires_at < now()`, on the
//! database clock) is false for a row once swept, and sweeping voids the claim token, so
//! the worker that lost its lease can never store its result afterwards.

use std::time::Duration;

use sqlx::PgPool;

use super::{LeasePolicy, QUEUE_CHANNEL, requeued_columns};
use crate::domain::model::now_ms;
use crate::store::StoreError;

/// What one sweep did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Swept {
    /// Missions put back in the queue.
    pub requeued: u64,
    /// Missions failed: their lease ran out `max_attempts` times.
    pub failed: u64,
    /// Missions cancelled: a cancel was asked for before their holder went silent.
    pub cancelled: u64,
}

/// How often a node sweeps: a few times per lease, so an expired lease is noticed soon
/// after it expires, but at most every 5 s.
pub fn period(policy: &LeasePolicy) -> Duration {
    (policy.lease / 4).clamp(Duration::from_millis(100), Duration::from_secs(5))
}

/// A running mission whose lease ran out, as the sweep reads it.
#[derive(sqlx::FromRow)]
struct Expired {
    id: String,
    lost_leases: i64,
    cancel_requested: i64,
    worker: Option<String>,
    node: Option<String>,
}

/// One sweep (see the module docs).
pub async fn sweep(pool: &PgPool, max_attempts: u32) -> Result<Swept, StoreError> {
    let mut tx = pool.begin().await?;
    let expired: Vec<Expired> = sqlx::query_as(
        "SELECT id, lost_leases, cancel_requested, worker, node FROM missions \
         WHERE status = 'running' AND lease_expires_at < now() \
         FOR UPDATE SKIP LOCKED",
    )
    .fetch_all(&mut *tx)
    .await?;
    let mut swept = Swept::default();
    for Expired {
        id,
        lost_leases,
        cancel_requested: cancel,
        worker,
        node,
    } in expired
    {
        let lost = lost_leases + 1;
        if cancel != 0 {
            sqlx::query(
                "UPDATE missions SET status = 'cancelled', finished_at = $2, claim_token = NULL, \
                 lease_expires_at = NULL, lost_leases = $3 WHERE id = $1",
            )
            .bind(&id)
            .bind(now_ms())
            .bind(lost)
            .execute(&mut *tx)
            .await?;
            swept.cancelled += 1;
        } else if lost >= i64::from(max_attempts) {
            let reason = format!(
                "its worker stopped reporting {lost} times (lease expired; last on worker {} \
                 of node {}); given up after --max-attempts {max_attempts}",
                worker.as_deref().unwrap_or("?"),
                node.as_deref().unwrap_or("?")
            );
            sqlx::query(
                "UPDATE missions SET status = 'failed', finished_at = $2, error = $3, \
                 claim_token = NULL, lease_expires_at = NULL, lost_leases = $4 WHERE id = $1",
            )
            .bind(&id)
            .bind(now_ms())
            .bind(reason)
            .bind(lost)
            .execute(&mut *tx)
            .await?;
            swept.failed += 1;
        } else {
            sqlx::query(concat!(
                "UPDATE missions SET lost_leases = $2, ",
                requeued_columns!(),
                " WHERE id = $1"
            ))
            .bind(&id)
            .bind(lost)
            .execute(&mut *tx)
            .await?;
            swept.requeued += 1;
        }
    }
    if swept.requeued > 0 {
        sqlx::query("SELECT pg_notify($1, 'swept')")
            .bind(QUEUE_CHANNEL)
            .execute(&mut *tx)
            .await?;
    }
    tx.commit().await?;
    Ok(swept)
}

/// Renew this node's heartbeat and forget nodes silent for ten leases.
async fn heartbeat(pool: &PgPool, node: &str, policy: &LeasePolicy) -> Result<(), StoreError> {
    sqlx::query("UPDATE nodes SET heartbeat_at = now() WHERE node = $1")
        .bind(node)
        .execute(pool)
        .await?;
    sqlx::query("DELETE FROM nodes WHERE heartbeat_at < now() - make_interval(secs => $1)")
        .bind(policy.lease.as_secs_f64() * 10.0)
        .execute(pool)
        .await?;
    Ok(())
}

/// The sweeper task of one node; runs until aborted (by the store's `close`).
pub async fn run(pool: PgPool, policy: LeasePolicy, node: String) {
    let mut tick = tokio::time::interval(period(&policy));
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    loop {
        tick.tick().await;
        match sweep(&pool, policy.max_attempts).await {
            Ok(s) if s != Swept::default() => tracing::warn!(
                requeued = s.requeued,
                failed = s.failed,
                cancelled = s.cancelled,
                "missions whose lease expired were swept"
            ),
            Ok(_) => {}
            Err(e) => tracing::warn!(error = %e, "lease sweep failed; retrying"),
        }
        if let Err(e) = heartbeat(&pool, &node, &policy).await {
            tracing::warn!(error = %e, "node heartbeat failed; retrying");
        }
    }
}
