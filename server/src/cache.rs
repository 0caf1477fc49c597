//! A read cache of finished missions' JSON, for the hottest route, `GET /api/missions/{id}`.
//!
//! A mission in a terminal state (`succeeded`, `failed`, `cancelled`) never changes again,
//! so its serialised view can be kept and served without touching the database or
//! serialising anything. Queued and running missions are always read from the store.
//! Bounded: when full, the whole cache is dropped and refills on demand (simple, and
//! with the default capacity a cold cache costs only a few thousand reads).

use std::collections::HashMap;
use std::sync::RwLock;

use axum::body::Bytes;
use uuid::Uuid;

/// Finished missions kept by default.
pub const DEFAULT_CAPACITY: usize = 10_000;

/// Serialised views of finished missions, by id.
pub struct FinishedCache {
    map: RwLock<HashMap<Uuid, Bytes>>,
    capacity: usize,
}

impl Default for FinishedCache {
    fn default() -> Self {
        Self::new(DEFAULT_CAPACITY)
    }
}

impl FinishedCache {
    /// A cache of at most `capacity` missions.
    pub fn new(capacity: usize) -> Self {
        Self {
            map: RwLock::new(HashMap::new()),
            capacity: capacity.max(1),
        }
    }

    /// The cached JSON of mission `id`.
    pub fn get(&self, id: Uuid) -> Option<Bytes> {
        self.map
            .read()
            .unwrap_or_else(|p| p.into_inner())
            .get(&id)
            .cloned()
    }

    /// Keep the JSON of a finished mission.
    pub fn put(&self, id: Uuid, json: Bytes) {
        let mut map = self.map.write().unwrap_or_else(|p| p.into_inner());
        if map.len() >= self.capacity {
            map.clear();
        }
        map.insert(id, json);
    }

    /// Missions cached now.
    pub fn len(&self) -> usize {
        self.map.read().unwrap_or_else(|p| p.into_inner()).len()
    }

    /// Nothing cached.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounded_and_exact() {
        let c = FinishedCache::new(2);
        let (a, b, d) = (Uuid::new_v4(), Uuid::new_v4(), Uuid::new_v4());
        c.put(a, Bytes::from_static(b"a"));
        c.put(b, Bytes::from_static(b"b"));
        assert_eq!(c.get(a).as_deref(), Some(&b"a"[..]));
        c.put(d, Bytes::from_static(b"d"));
        assert!(c.len() <= 2);
        assert_eq!(c.get(d).as_deref(), Some(&b"d"[..]));
    }
}
