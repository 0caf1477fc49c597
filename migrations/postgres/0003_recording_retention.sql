-- Issue #18: bounded disk (the SQLite schema's 0004): when the retention policy deleted a
-- mission's recording (its mission_frames row); its result and victims are kept.
ALTER TABLE missions ADD COLUMN recording_pruned_at BIGINT;
