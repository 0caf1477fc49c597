-- Issue #25: the explorer's map is updated every `map_period_s` (0.2 s when left out).
-- Everything stored before it mapped every look: its requests (missions, batches and
-- sweeps, queued ones included, which run as they were asked) and its results say so
-- explicitly with `map_period_s: 0.1` (the look period, or less: every look). The
-- documents are compact serde JSON in which the explorer's options are the only object
-- under an `explorer` key (frames, whose grids also have one, are binary blobs); a text
-- replacement leaves every number as it was (bit for bit).
UPDATE missions SET request = REPLACE(request, '"explorer":{', '"explorer":{"map_period_s":0.1,');
UPDATE missions SET result = REPLACE(result, '"explorer":{', '"explorer":{"map_period_s":0.1,')
    WHERE result IS NOT NULL;
UPDATE batches SET request = REPLACE(request, '"explorer":{', '"explorer":{"map_period_s":0.1,');
