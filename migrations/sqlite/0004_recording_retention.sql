-- Issue #18: bounded disk. The retention policy (--max-recordings-bytes,
-- --max-recording-age-s) deletes the oldest recordings (their mission_frames rows); the
-- mission keeps its result and per-victim rows and records when its recording went, so
-- GET …/frames can answer 410 rather than 404.
ALTER TABLE missions ADD COLUMN recording_pruned_at INTEGER;
