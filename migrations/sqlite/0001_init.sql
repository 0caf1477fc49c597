-- SAR Mission Control schema, version 1.
-- Times are Unix milliseconds (INTEGER); JSON documents are TEXT; seeds are u64 stored
-- bit-for-bit in a signed INTEGER (the application casts back).

-- Custom scenarios stored through POST /api/scenarios (built-ins live in sim-core).
CREATE TABLE scenarios (
    name        TEXT PRIMARY KEY NOT NULL,
    spec        TEXT NOT NULL,
    created_at  INTEGER NOT NULL
);

-- A batch: one request that expands into many missions.
CREATE TABLE batches (
    id             TEXT PRIMARY KEY NOT NULL,
    request        TEXT NOT NULL,
    mission_count  INTEGER NOT NULL,
    created_at     INTEGER NOT NULL
);

-- Missions are the queue and the history at once: a worker claims the oldest queued row of
-- the highest priority; a restart finds every accepted mission here.
CREATE TABLE missions (
    seq               INTEGER PRIMARY KEY AUTOINCREMENT,
    id                TEXT NOT NULL UNIQUE,
    batch_id          TEXT REFERENCES batches(id),
    priority          INTEGER NOT NULL DEFAULT 0,
    status            TEXT NOT NULL
                      CHECK (status IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
    scenario          TEXT NOT NULL,
    team              TEXT NOT NULL,
    detector          TEXT NOT NULL,
    seed              INTEGER NOT NULL,
    request           TEXT NOT NULL,
    scenario_spec     TEXT,
    time_limit_s      REAL NOT NULL,
    sim_time_s        REAL NOT NULL DEFAULT 0,
    attempts          INTEGER NOT NULL DEFAULT 0,
    claim_token       TEXT,
    worker            TEXT,
    cancel_requested  INTEGER NOT NULL DEFAULT 0,
    created_at        INTEGER NOT NULL,
    started_at        INTEGER,
    finished_at       INTEGER,
    error             TEXT,
    outcome           TEXT,
    mission_time_s    REAL,
    search_time_s     REAL,
    rescue_time_s     REAL,
    wall_time_s       REAL,
    result            TEXT
);
CREATE INDEX missions_queue ON missions (status, priority DESC, seq);
CREATE INDEX missions_batch ON missions (batch_id, seq);
CREATE INDEX missions_group ON missions (scenario, detector, team);

-- One row per victim of a finished mission: queryable without parsing result JSON.
CREATE TABLE mission_victims (
    mission_id      TEXT NOT NULL REFERENCES missions(id),
    victim_id       TEXT NOT NULL,
    true_x          REAL NOT NULL,
    true_y          REAL NOT NULL,
    detected_by     TEXT,
    detected_at_s   REAL,
    reported_x      REAL,
    reported_y      REAL,
    report_error_m  REAL,
    reached_at_s    REAL,
    PRIMARY KEY (mission_id, victim_id)
);

-- Recorded frames and events of a finished mission: one gzip'd JSON document each.
CREATE TABLE mission_frames (
    mission_id   TEXT PRIMARY KEY NOT NULL REFERENCES missions(id),
    encoding     TEXT NOT NULL,
    frame_count  INTEGER NOT NULL,
    event_count  INTEGER NOT NULL,
    raw_bytes    INTEGER NOT NULL,
    data         BLOB NOT NULL
);
