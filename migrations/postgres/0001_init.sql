-- SAR Mission Control schema on PostgreSQL, version 1: the SQLite schema (both of its
-- migrations) plus what a queue shared by many nodes needs: leases, the node holding a
-- claim, and the nodes themselves.
-- Times the application shows are Unix milliseconds (BIGINT), as on SQLite; leases and
-- heartbeats are on the database clock (TIMESTAMPTZ, now()), never a node's clock.
-- Documents (requests, results, scenarios) are TEXT, not JSONB: JSONB rewrites numbers
-- (-0.0 → 0, 1e-7 → 0.0000001), and results must read back bit for bit.

CREATE TABLE scenarios (
    name        TEXT PRIMARY KEY NOT NULL,
    spec        TEXT NOT NULL,
    created_at  BIGINT NOT NULL
);

CREATE TABLE batches (
    id             TEXT PRIMARY KEY NOT NULL,
    request        TEXT NOT NULL,
    mission_count  BIGINT NOT NULL,
    created_at     BIGINT NOT NULL
);

CREATE TABLE missions (
    seq                BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
    id                 TEXT NOT NULL UNIQUE,
    batch_id           TEXT REFERENCES batches(id),
    priority           BIGINT NOT NULL DEFAULT 0,
    status             TEXT NOT NULL
                       CHECK (status IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
    scenario           TEXT NOT NULL,
    team               TEXT NOT NULL,
    detector           TEXT NOT NULL,
    seed               BIGINT NOT NULL,
    request            TEXT NOT NULL,
    scenario_spec      TEXT,
    time_limit_s       DOUBLE PRECISION NOT NULL,
    sim_time_s         DOUBLE PRECISION NOT NULL DEFAULT 0,
    attempts           BIGINT NOT NULL DEFAULT 0,
    -- Claims whose lease ran out (the holder died, hung or lost its network); the
    -- sweeper fails the mission when this reaches the node's --max-attempts.
    lost_leases        BIGINT NOT NULL DEFAULT 0,
    claim_token        TEXT,
    worker             TEXT,
    -- The node (process) holding the claim: its live endpoint is in `workers`.
    node               TEXT,
    lease_expires_at   TIMESTAMPTZ,
    cancel_requested   BIGINT NOT NULL DEFAULT 0,
    created_at         BIGINT NOT NULL,
    started_at         BIGINT,
    finished_at        BIGINT,
    error              TEXT,
    outcome            TEXT,
    mission_time_s     DOUBLE PRECISION,
    search_time_s      DOUBLE PRECISION,
    rescue_time_s      DOUBLE PRECISION,
    wall_time_s        DOUBLE PRECISION,
    controller_done_s  DOUBLE PRECISION,
    result             TEXT
);
CREATE INDEX missions_queue ON missions (priority DESC, seq) WHERE status = 'queued';
CREATE INDEX missions_leases ON missions (lease_expires_at) WHERE status = 'running';
CREATE INDEX missions_node ON missions (node) WHERE status = 'running';
CREATE INDEX missions_batch ON missions (batch_id, seq);
CREATE INDEX missions_group ON missions (scenario, detector, team);
CREATE INDEX missions_status ON missions (status, seq);

CREATE TABLE mission_victims (
    mission_id              TEXT NOT NULL REFERENCES missions(id),
    victim_id               TEXT NOT NULL,
    true_x                  DOUBLE PRECISION NOT NULL,
    true_y                  DOUBLE PRECISION NOT NULL,
    detected_by             TEXT,
    detected_at_s           DOUBLE PRECISION,
    reported_x              DOUBLE PRECISION,
    reported_y              DOUBLE PRECISION,
    report_error_m          DOUBLE PRECISION,
    reached_at_s            DOUBLE PRECISION,
    passed_undetected_at_s  DOUBLE PRECISION,
    sightings               BIGINT,
    PRIMARY KEY (mission_id, victim_id)
);

CREATE TABLE mission_frames (
    mission_id   TEXT PRIMARY KEY NOT NULL REFERENCES missions(id),
    encoding     TEXT NOT NULL,
    frame_count  BIGINT NOT NULL,
    event_count  BIGINT NOT NULL,
    raw_bytes    BIGINT NOT NULL,
    data         BYTEA NOT NULL
);

-- Every node that runs workers, with its heartbeat (database clock) and the internal
-- endpoint from which API nodes relay the live stream of the missions it simulates.
CREATE TABLE nodes (
    node          TEXT PRIMARY KEY NOT NULL,
    live_url      TEXT,
    workers       BIGINT NOT NULL,
    started_at    TIMESTAMPTZ NOT NULL DEFAULT now(),
    heartbeat_at  TIMESTAMPTZ NOT NULL DEFAULT now()
);
