-- Issue #12: both end points, honestly. The study's own end point beside the ground-truth
-- mission time, and per victim the drive-by of an undetected victim (which counts for
-- nothing) and how many detections were attributed to it. Results of the old shape keep
-- NULL here (and read back from their JSON with the same defaults).
ALTER TABLE missions ADD COLUMN controller_done_s REAL;
ALTER TABLE mission_victims ADD COLUMN passed_undetected_at_s REAL;
ALTER TABLE mission_victims ADD COLUMN sightings INTEGER;
