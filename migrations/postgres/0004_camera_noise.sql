-- Issue #26: camera pixel noise (`field_noise.camera`, on when left out of a request).
-- Everything stored before it ran without it: its requests (missions, batches and sweeps,
-- queued ones included, which run as they were asked) say so explicitly. The documents
-- are compact serde JSON whose FieldNoise ends in its `gusts` member, a key no other
-- stored object has; a text replacement leaves every number as it was (bit for bit).
UPDATE missions SET request = REPLACE(request, '"gusts":true}', '"gusts":true,"camera":false}');
UPDATE missions SET request = REPLACE(request, '"gusts":false}', '"gusts":false,"camera":false}');
UPDATE batches SET request = REPLACE(request, '"gusts":true}', '"gusts":true,"camera":false}');
UPDATE batches SET request = REPLACE(request, '"gusts":false}', '"gusts":false,"camera":false}');
