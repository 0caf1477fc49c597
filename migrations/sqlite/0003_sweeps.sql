-- Issue #14: sweeps and batch control. A sweep is a batch whose missions each belong to
-- one grid point (`kind = 'sweep'`, `missions.sweep_point`); batches and sweeps carry
-- tags (a JSON array of strings) and a note; a retried mission is a new row pointing at
-- the attempt it replaces (`retry_of`, unique: one retry per attempt, so two racing
-- retries cannot both re-queue it).
ALTER TABLE batches ADD COLUMN kind TEXT NOT NULL DEFAULT 'batch';
ALTER TABLE batches ADD COLUMN tags TEXT NOT NULL DEFAULT '[]';
ALTER TABLE batches ADD COLUMN note TEXT NOT NULL DEFAULT '';
ALTER TABLE missions ADD COLUMN sweep_point INTEGER;
ALTER TABLE missions ADD COLUMN retry_of TEXT;
CREATE UNIQUE INDEX missions_retry_of ON missions (retry_of) WHERE retry_of IS NOT NULL;
