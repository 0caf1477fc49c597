openapi: 3.1.0
info:
  title: SAR Mission Control API
  version: 0.1.0
  summary: Submit, watch and compare simulated search-and-rescue missions.
  description: |
    JSON in and out (snake_case; enum values as in the `sar` CLI). Every error answer has
    one shape, `Error`: `{"error": {"code", "message", "field"}}`, where `field` names the
    request field that is wrong (a JSON path such as `scenario_spec.victims[1].position`,
    a query parameter, or `id` for a path parameter) or is null.

    Status codes: 400 malformed JSON, bad query or path parameter; 401 missing API token
    (only when the server runs with `--api-token`: for POST requests, and with `--private`
    also for GET of `/api/...` and `/metrics`; `WWW-Authenticate: Bearer`); 404 unknown
    resource or route; 405 wrong method; 408 request timeout; 409 state conflict; 413 body
    too large; 415 body not `application/json`; 422 well-formed body with a wrong,
    unknown, missing or out-of-range field; 429 queue full (with `Retry-After`); 503
    shutting down or database unavailable.

    Objects defined by the simulation library (`MissionResult`, `Frame`, `Event`,
    `Scenario` and their parts) may gain fields in later versions; clients must ignore
    unknown fields there. The service's own objects are closed.
  license:
    name: MIT
servers:
  - url: http://127.0.0.1:8080
paths:
  /api/missions:
    post:
      operationId: createMission
      summary: Submit one mission
      description: |
        The mission is stored in SQLite (queued) before the answer is sent. Single missions
        are claimed before batch missions. Give exactly one of `scenario` and
        `scenario_spec`.

        Recording budget: `frame_rate_hz × time_limit_s` frames (plus, for `slam_ugv`, one
        frame unit per 100 cells of the occupancy-grid snapshot recorded with every 10th
        frame, which grows with the arena) must fit the server's per-mission budget
        (`--max-frames-per-mission`, default 400,000 frame units: 6 h at 10 Hz with
        room to spare); beyond it 422 naming `frame_rate_hz`. A mission's memory bound
        (docs/operations.md, `--max-mission-memory-mb`) beyond the server's is refused
        with 422 naming the field that contributes most.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/MissionRequest' }
      responses:
        '202':
          description: Accepted and queued.
          headers:
            Location:
              description: URL of the mission.
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Mission' }
          links:
            GetMission:
              operationId: getMission
              parameters: { id: '$response.body#/id' }
            CancelMission:
              operationId: cancelMission
              parameters: { id: '$response.body#/id' }
            GetMissionFrames:
              operationId: getMissionFrames
              parameters: { id: '$response.body#/id' }
            GetMissionEvents:
              operationId: getMissionEvents
              parameters: { id: '$response.body#/id' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '429': { $ref: '#/components/responses/QueueFull' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
    get:
      operationId: listMissions
      summary: List missions, newest first, with cursor pagination
      parameters:
        - { $ref: '#/components/parameters/scenario' }
        - { $ref: '#/components/parameters/team' }
        - { $ref: '#/components/parameters/detector' }
        - { $ref: '#/components/parameters/status' }
        - { $ref: '#/components/parameters/batch' }
        - name: limit
          in: query
          description: Page size.
          schema: { type: integer, minimum: 1, maximum: 500, default: 50 }
        - name: next
          in: query
          description: |
            The `next` cursor of the previous page. Opaque to clients; the server gives and
            takes a positive decimal integer of at most 18 digits (400 naming `next` for
            anything else).
          schema: { type: string, pattern: '^[1-9][0-9]{0,17}$' }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '200':
          description: A page of missions.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/MissionList' }
        '400': { $ref: '#/components/responses/BadRequest' }
  /api/missions.csv:
    get:
      operationId: exportMissions
      summary: Every matching mission as CSV, oldest first
      description: |
        Every mission that matches the filters, oldest first (in the order they were
        accepted), streamed a page at a time; there is no `limit` and no cursor (use
        `GET /api/missions` to page, newest first). Retried attempts are listed too.
      parameters:
        - { $ref: '#/components/parameters/scenario' }
        - { $ref: '#/components/parameters/team' }
        - { $ref: '#/components/parameters/detector' }
        - { $ref: '#/components/parameters/status' }
        - { $ref: '#/components/parameters/batch' }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '200':
          description: |
            Header `id,batch_id,status,scenario,team,detector,ugv_start,seed,noise,time_limit_s,outcome,mission_time_s,search_time_s,rescue_time_s,sim_time_s,wall_time_s,real_time_factor,steps,victims,victims_reached,ugv_collisions,uav_path_m,ugv_path_m,radio_sent,radio_received,radio_rejected,created_at,finished_at,error,controller_done_s,victims_passed_undetected,false_detections,ugv_planner,spotting,visit_order,approach_limit_m,avoid_timeout_s`,
            one row per mission; empty cells for values a mission does not have (the
            result's columns of a mission without a result). The columns:
            - `id`: the mission's id.
            - `batch_id`: its batch or sweep, empty for a single mission.
            - `status`: `MissionStatus`.
            - `scenario`: the scenario's name.
            - `team`: the team, as `Team` names it.
            - `detector`: `Detector`.
            - `ugv_start`: `UgvStart`.
            - `seed`: the seed.
            - `noise`: `true` or `false`.
            - `time_limit_s`: the simulated-time limit, s.
            - `outcome`: `Outcome` of the result.
            - `mission_time_s`: simulated time at which every victim was reached, s (empty unless `outcome` is `success`).
            - `search_time_s`: simulated time at which the search ended (the UAV's coverage path, the SLAM robot's initial scan), s.
            - `rescue_time_s`: `mission_time_s` − `search_time_s`, s.
            - `sim_time_s`: simulated time the mission ran, s.
            - `wall_time_s`: wall-clock time the simulation took, s.
            - `real_time_factor`: `sim_time_s` / `wall_time_s`.
            - `steps`: physics steps taken.
            - `victims`: victims in the scenario.
            - `victims_reached`: victims a UGV reached.
            - `ugv_collisions`: UGV collision starts with rocks, boxes or walls.
            - `uav_path_m`: distance the UAVs flew, m.
            - `ugv_path_m`: distance the UGVs drove, m.
            - `radio_sent`, `radio_received`, `radio_rejected`: the radio counters of `RadioStats`.
            - `created_at`: when it was accepted (RFC 3339).
            - `finished_at`: when it ended (RFC 3339), empty while it has not.
            - `error`: why it failed, empty otherwise.
            - `controller_done_s`: simulated time at which the UGV's controller believed its work finished, s (`MissionResult.controller_done_s`).
            - `victims_passed_undetected`: victims a robot drove past without detecting them.
            - `false_detections`: detections attributed to no victim.
            - `ugv_planner`, `spotting`, `visit_order`, `approach_limit_m`, `avoid_timeout_s`: the mission options of the same names (`approach_limit_m` and `avoid_timeout_s` empty for none).
          content:
            text/csv:
              schema: { type: string }
        '400': { $ref: '#/components/responses/BadRequest' }
        '429': { $ref: '#/components/responses/Busy' }
  /api/missions/{id}:
    get:
      operationId: getMission
      summary: One mission with its status, progress and (once finished) result
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '200':
          description: The mission.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Mission' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '404': { $ref: '#/components/responses/NotFound' }
  /api/missions/{id}/cancel:
    post:
      operationId: cancelMission
      summary: Stop a queued or running mission
      description: |
        A queued mission is cancelled at once (200, no result). A running one is asked to
        stop; the answer waits up to 3 s: 200 once it is cancelled (its partial result is
        kept, outcome `cancelled`), 202 if it is still stopping. No request body.
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
        '200':
          description: Cancelled.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Mission' }
        '202':
          description: Cancel requested; the mission is still stopping.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Mission' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
  /api/missions/{id}/frames:
    get:
      operationId: getMissionFrames
      summary: The recorded frames and events of a finished mission (replay), or a part of them
      description: |
        Decoded from the stored blob (zstd-compressed MessagePack); compressed with gzip when
        the client accepts it. `from_s` and `to_s` keep the frames and events of that
        simulated-time window; `every` keeps one frame in that many (the first kept), and
        `frame_rate_hz` is then the rate of the frames answered. Streamed: written as it is
        decoded, so a long replay starts at once and the server holds only a few chunks of
        it. A heavy route (at most `--max-heavy-requests` in flight, 429 beyond); 410 once
        the retention policy deleted the recording.
      parameters:
        - { $ref: '#/components/parameters/id' }
        - name: from_s
          in: query
          description: Earliest simulated time, s.
          schema: { type: number, minimum: 0 }
        - name: to_s
          in: query
          description: Latest simulated time, s (before `from_s`, the window is empty).
          schema: { type: number, minimum: 0 }
        - name: every
          in: query
          description: Keep one frame in this many.
          schema: { type: integer, minimum: 1, maximum: 1000000 }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '200':
          description: The replay.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Replay' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
        '429': { $ref: '#/components/responses/Busy' }
        '410': { $ref: '#/components/responses/Pruned' }
  /api/missions/{id}/events:
    get:
      operationId: getMissionEvents
      summary: The recorded events of an ended mission (the Replay page's timeline)
      description: Detections, radio messages, phase changes, arrivals, abandoned targets and collisions, in time order, without the frames. A mission that ended without running (failed, or cancelled while queued) answers an empty list; 404 is for an unknown mission, 409 for one still queued or running.
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '200':
          description: The events.
          content:
            application/json:
              schema:
                type: object
                additionalProperties: false
                required: [mission_id, events]
                properties:
                  mission_id: { type: string, format: uuid }
                  events:
                    type: array
                    items: { $ref: '#/components/schemas/Event' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
        '429': { $ref: '#/components/responses/Busy' }
        '410': { $ref: '#/components/responses/Pruned' }
  /api/missions/{id}/live:
    get:
      operationId: watchMission
      summary: Watch a mission live over a WebSocket
      description: |
        Upgrade to a WebSocket (101). Server messages are JSON text, in this order: one
        `LiveSnapshot`; then `LiveFrame` and `LiveEvent` messages as the simulation records
        them (frames in time order; a viewer that reads too slowly skips the oldest ones);
        last one `LiveResult`, after which the server closes with code 1000. Joining a
        finished mission gives the snapshot and the result at once. A server shutdown
        closes with 1001; a mission put back in the queue closes with 1012. Client messages
        are not commands: each gets a `LiveError` reply.
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '101':
          description: Switching to the WebSocket protocol.
          content:
            application/json:
              schema:
                oneOf:
                  - { $ref: '#/components/schemas/LiveSnapshot' }
                  - { $ref: '#/components/schemas/LiveFrame' }
                  - { $ref: '#/components/schemas/LiveEvent' }
                  - { $ref: '#/components/schemas/LiveResult' }
                  - { $ref: '#/components/schemas/LiveError' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '404': { $ref: '#/components/responses/NotFound' }
  /api/batches:
    post:
      operationId: createBatch
      summary: Submit scenarios × teams × seeds at once
      description: |
        Give exactly one of `scenario` / `scenarios`, and exactly one of `seeds` / `count`
        (with an optional `seed_start`, default 0). Every scenario runs with every team
        (default both) on the same seeds, at most 10,000 missions per batch. With
        `until_ci_half_width` and `max_count`, the batch adds as many seeds as it started
        with whenever all its missions have ended, until the widest RMST-ratio 95 % CI
        half-width over its groups is at most the target or it holds `max_count` seeds.

        Each mission must fit the per-mission recording budget (see `createMission`), and
        all of them together the per-batch budget (`--max-frames-per-batch`, default
        100,000,000 frame units); beyond either the batch is refused whole with 422 naming
        `frame_rate_hz`, and nothing is queued.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/BatchRequest' }
      responses:
        '202':
          description: Accepted; every mission is queued.
          headers:
            Location:
              description: URL of the batch.
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/BatchAccepted' }
          links:
            GetBatch:
              operationId: getBatch
              parameters: { id: '$response.body#/id' }
            ListBatchMissions:
              operationId: listMissions
              parameters: { batch: '$response.body#/id' }
            ExportBatchMissions:
              operationId: exportMissions
              parameters: { batch: '$response.body#/id' }
            GetBatchComparisons:
              operationId: getComparisons
              parameters: { batch: '$response.body#/id' }
            ExportBatchComparisons:
              operationId: exportComparisons
              parameters: { batch: '$response.body#/id' }
            GetFirstMission:
              operationId: getMission
              parameters: { id: '$response.body#/missions/0/id' }
            CancelFirstMission:
              operationId: cancelMission
              parameters: { id: '$response.body#/missions/0/id' }
            AnnotateBatch:
              operationId: annotateBatch
              parameters: { id: '$response.body#/id' }
            CancelBatch:
              operationId: cancelBatch
              parameters: { id: '$response.body#/id' }
            RetryBatch:
              operationId: retryBatch
              parameters: { id: '$response.body#/id' }
            ExtendBatch:
              operationId: extendBatch
              parameters: { id: '$response.body#/id' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '429': { $ref: '#/components/responses/QueueFull' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
    get:
      operationId: listBatches
      summary: Batches, newest first
      parameters:
        - { $ref: '#/components/parameters/tag' }
      responses:
        '200':
          description: The batches (those with the tag only, when given).
          content:
            application/json:
              schema: { $ref: '#/components/schemas/BatchList' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /api/batches/{id}:
    get:
      operationId: getBatch
      summary: A batch's progress and the comparison of its finished missions
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '200':
          description: The batch.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Batch' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '404': { $ref: '#/components/responses/NotFound' }
    patch:
      operationId: annotateBatch
      summary: Replace a batch's tags and/or note
      parameters:
        - { $ref: '#/components/parameters/id' }
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/AnnotateRequest' }
      responses:
        '200':
          description: The tags and note now.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Annotations' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/batches/{id}/layouts/{index}:
    get:
      operationId: getBatchLayout
      summary: One layout a batch runs every team on
      description: Regenerated from the batch's stored parameters and its base scenario, bit for bit the scenario its missions ran in. Layouts are numbered scenario-major (layout `i` of the `k`-th scenario is `k × count + i`). 404 for a batch without layouts or an index beyond them.
      parameters:
        - { $ref: '#/components/parameters/id' }
        - { name: index, in: path, required: true, schema: { type: integer, minimum: 0 } }
      responses:
        '200':
          description: The layout.
          content:
            application/json:
              schema:
                type: object
                additionalProperties: false
                required: [index, base, scenario_hash, scenario]
                properties:
                  index: { type: integer, minimum: 0 }
                  base: { type: string, description: The scenario whose floor it was drawn on. }
                  scenario_hash: { type: string, description: The content hash its missions' results record. }
                  scenario: { $ref: '#/components/schemas/Scenario' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /api/batches/{id}/cancel:
    post:
      operationId: cancelBatch
      summary: Cancel a batch's queued missions and stop its running ones
      description: Queued missions are cancelled at once; running ones are asked to stop and end `cancelled` within a progress report. Cancelling again is harmless.
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '200':
          description: What was cancelled.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/BatchCancel' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/batches/{id}/retry:
    post:
      operationId: retryBatch
      summary: Queue the failed and cancelled missions again, as new attempts
      description: |
        Every failed or cancelled mission that no retry replaces yet becomes a new mission
        (new id, `retry_of` naming the attempt); the old attempts stay in `missions`, and
        counts and statistics read only the missions no retry replaces. 409
        `nothing_to_retry` when there is none; 409 `changed_meanwhile` when another retry
        or extend of the batch won a race (send the request again).
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '202':
          description: Queued.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Queued' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
        '429': { $ref: '#/components/responses/QueueFull' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/batches/{id}/extend:
    post:
      operationId: extendBatch
      summary: Add seeds to a batch
      description: |
        `count` more seeds after the largest so far, or explicit `seeds` not run yet, each
        run for every scenario × team. What the batch holds decides the rest, so these are
        409: `seed_taken` (a seed has run already), `batch_full` (past 10,000 missions),
        `seeds_exhausted` (no seed after the largest), `changed_meanwhile` (another retry or
        extend won a race: send the request again).
      parameters:
        - { $ref: '#/components/parameters/id' }
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/ExtendRequest' }
      responses:
        '202':
          description: Queued.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Queued' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '429': { $ref: '#/components/responses/QueueFull' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/sweeps:
    post:
      operationId: createSweep
      summary: Submit a parameter sweep (grid points × teams × seeds)
      description: |
        A base mission request, axes to vary over it (any option that changes behaviour,
        the scenario, the generator's parameters), teams and seeds. Axes are taken in the
        order of their names and the grid is their product, the last axis varying fastest;
        missions run seed-major. At most 10,000 points and 100,000 missions, accepted in
        one transaction. Each point is checked as a mission request is: an error names
        `axes.<axis>` (with the value) or `base.<field>`. Every mission must fit the
        per-mission recording budget and all of them together the per-batch one (see
        `createBatch`; 422 naming `base.frame_rate_hz`, nothing queued).
        `POST /api/sweeps/preview` shows the expansion without queueing anything.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/SweepRequest' }
      responses:
        '202':
          description: Accepted; every mission is queued.
          headers:
            Location:
              description: URL of the sweep.
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SweepAccepted' }
          links:
            GetSweep:
              operationId: getSweep
              parameters: { id: '$response.body#/id' }
            ExportSweep:
              operationId: exportSweep
              parameters: { id: '$response.body#/id' }
            GetFirstPoint:
              operationId: getSweepPoint
              parameters: { id: '$response.body#/id', index: '0' }
            AnnotateSweep:
              operationId: annotateSweep
              parameters: { id: '$response.body#/id' }
            CancelSweep:
              operationId: cancelSweep
              parameters: { id: '$response.body#/id' }
            RetrySweep:
              operationId: retrySweep
              parameters: { id: '$response.body#/id' }
            ExtendSweep:
              operationId: extendSweep
              parameters: { id: '$response.body#/id' }
            ListSweepMissions:
              operationId: listMissions
              parameters: { batch: '$response.body#/id' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '429': { $ref: '#/components/responses/QueueFull' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
    get:
      operationId: listSweeps
      summary: Sweeps, newest first
      parameters:
        - { $ref: '#/components/parameters/tag' }
      responses:
        '200':
          description: The sweeps (those with the tag only, when given).
          content:
            application/json:
              schema: { $ref: '#/components/schemas/BatchList' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /api/sweeps/preview:
    post:
      operationId: previewSweep
      summary: What a sweep request expands into, before launch (nothing is queued)
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/SweepRequest' }
      responses:
        '200':
          description: The expansion.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SweepPreview' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /api/sweeps/{id}:
    get:
      operationId: getSweep
      summary: A sweep's progress and the statistics of every grid point
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '200':
          description: The sweep.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Sweep' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/Unavailable' }
    patch:
      operationId: annotateSweep
      summary: Replace a sweep's tags and/or note
      parameters:
        - { $ref: '#/components/parameters/id' }
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/AnnotateRequest' }
      responses:
        '200':
          description: The tags and note now.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Annotations' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/sweeps/{id}/points.csv:
    get:
      operationId: exportSweep
      summary: The grid as CSV, one row per point × team
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '200':
          description: |
            Header `point,scenario`, then one column per axis (named by the axis, in grid
            order), then `team,n,succeeded,success_rate,success_ci95_low,success_ci95_high,mean_s,ci95_low,ci95_high,rmst_s,rmst_ci95_low,rmst_ci95_high,uav_slam_rmst_ratio,rmst_ratio_ci95_low,rmst_ratio_ci95_high,uav_sooner_a12,a12_ci95_low,a12_ci95_high,ratio_of,pairs,pair_layouts,drone_first,ground_first,ties,drone_win_rate,win_rate_ci95_low,win_rate_ci95_high,paired_difference_s,paired_difference_ci95_low,paired_difference_ci95_high,paired_ratio,paired_ratio_ci95_low,paired_ratio_ci95_high,warnings,verdict,deadline_s,p_within_deadline,p_within_deadline_ci95_low,p_within_deadline_ci95_high,crossover_axis,crossover_value,crossover_ci95_low,crossover_ci95_high,crossover_no_crossing_share,deadline_crossover_value`
            `team` is the composition the row's team is at the point (its own name:
            `explorer_ugv`, `explorer_2ugv`, …). A team's comparison cells (ratio, A12,
            paired section, warning codes separated by `;`, verdict) are its comparison with
            the reference, the reference's row those of the first comparison; `ratio_of`
            names the two teams they compare, `first/second` (ratios divide `first`'s times:
            the drone team's when the two are of different kinds; the column names keep
            their old `uav_slam` words). `deadline_s` and `p_within_deadline*`: the row's
            team's probability of reaching everyone within the deadline; `crossover_*`: the
            crossover of the row's comparison along the first numeric axis through this
            point (the same on every row of its curve; `crossover_value` empty without a
            single crossing). Empty cells for values that cannot be computed.
          content:
            text/csv:
              schema: { type: string }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /api/sweeps/{id}/points/{index}:
    get:
      operationId: getSweepPoint
      summary: One grid point's full comparison, rescue curves included
      parameters:
        - { $ref: '#/components/parameters/id' }
        - name: index
          in: path
          required: true
          description: The point's index (404 beyond the grid).
          schema: { type: string, pattern: '^[0-9]+$' }
      responses:
        '200':
          description: The point.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SweepPointDetail' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /api/sweeps/{id}/cancel:
    post:
      operationId: cancelSweep
      summary: Cancel a sweep's queued missions and stop its running ones
      description: Queued missions are cancelled at once; running ones are asked to stop and end `cancelled` within a progress report. Cancelling again is harmless.
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '200':
          description: What was cancelled.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/BatchCancel' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/sweeps/{id}/retry:
    post:
      operationId: retrySweep
      summary: Queue the failed and cancelled missions again, as new attempts
      description: |
        Every failed or cancelled mission that no retry replaces yet becomes a new mission
        (new id, `retry_of` naming the attempt); the old attempts stay in `missions`, and
        counts and statistics read only the missions no retry replaces. 409
        `nothing_to_retry` when there is none; 409 `changed_meanwhile` when another retry
        or extend of the sweep won a race (send the request again).
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '202':
          description: Queued.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Queued' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
        '429': { $ref: '#/components/responses/QueueFull' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/sweeps/{id}/extend:
    post:
      operationId: extendSweep
      summary: Add seeds to a sweep
      description: |
        `count` more seeds after the largest so far, or explicit `seeds` not run yet, each
        run at every point × team. What the sweep holds decides the rest, so these are 409:
        `seed_taken` (a seed has run already), `batch_full` (past 100,000 missions),
        `seeds_exhausted` (no seed after the largest), `changed_meanwhile` (another retry or
        extend won a race: send the request again).
      parameters:
        - { $ref: '#/components/parameters/id' }
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/ExtendRequest' }
      responses:
        '202':
          description: Queued.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Queued' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '429': { $ref: '#/components/responses/QueueFull' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/reports:
    post:
      operationId: createReport
      summary: Submit a site report (compositions × layouts × seeds on one site)
      description: |
        For one site — a built-in or stored `scenario`, an inline `scenario_spec`, or a
        `generator` floor — every composition of `compositions` runs every layout of
        `layouts` with the same `seeds` (paired). The report is a batch (kind `report`):
        batch control, progress, the recording budget (see `createBatch`) and durability
        are the batches'. Every field is checked and a bad one refused 422 naming it:
        `compositions[i]` (a composition above the team limits or without room to start on
        the site), `compositions` (empty), `deadline_s` (≤ 0 or beyond the time limit),
        `level` (outside (0, 1)), `costs.uav` / `costs.ugv` (negative), and any mission
        option as in `createBatch`.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/ReportRequest' }
      responses:
        '202':
          description: Accepted; every mission is queued.
          headers:
            Location:
              description: URL of the report.
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/ReportAccepted' }
          links:
            GetReport:
              operationId: getReport
              parameters: { id: '$response.body#/id' }
            GetReportSite:
              operationId: getReportSite
              parameters: { id: '$response.body#/id' }
            AnnotateReport:
              operationId: annotateReport
              parameters: { id: '$response.body#/id' }
            CancelReport:
              operationId: cancelReport
              parameters: { id: '$response.body#/id' }
            RetryReport:
              operationId: retryReport
              parameters: { id: '$response.body#/id' }
            ExtendReport:
              operationId: extendReport
              parameters: { id: '$response.body#/id' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '429': { $ref: '#/components/responses/QueueFull' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
    get:
      operationId: listReports
      summary: Site reports, newest first
      parameters:
        - { $ref: '#/components/parameters/tag' }
      responses:
        '200':
          description: The reports (those with the tag only, when given).
          content:
            application/json:
              schema: { $ref: '#/components/schemas/BatchList' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /api/reports/preview:
    post:
      operationId: previewReport
      summary: What a report request would run, before launch (nothing is queued)
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/ReportRequest' }
      responses:
        '200':
          description: The plan.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/ReportPreview' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /api/reports/{id}:
    get:
      operationId: getReport
      summary: A report's progress, its ranked table and verdict
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '200':
          description: The report (partial while its missions run).
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Report' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/Unavailable' }
    patch:
      operationId: annotateReport
      summary: Replace a report's tags and/or note
      parameters:
        - { $ref: '#/components/parameters/id' }
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/AnnotateRequest' }
      responses:
        '200':
          description: The tags and note now.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Annotations' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/reports/{id}/site:
    get:
      operationId: getReportSite
      summary: The report's site as its missions run it (its first layout, or the scenario itself)
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '200':
          description: The site.
          content:
            application/json:
              schema:
                type: object
                additionalProperties: false
                required: [index, base, scenario_hash, scenario]
                properties:
                  index: { type: integer, minimum: 0, description: 'The layout shown (0).' }
                  base: { type: string, description: The site's scenario name. }
                  scenario_hash: { type: string, description: The content hash its missions' results record. }
                  scenario: { $ref: '#/components/schemas/Scenario' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /api/reports/{id}/cancel:
    post:
      operationId: cancelReport
      summary: Cancel a report's queued missions and stop its running ones
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '200':
          description: What was cancelled.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/BatchCancel' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/reports/{id}/retry:
    post:
      operationId: retryReport
      summary: Queue a report's failed and cancelled missions again, as new attempts
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '202':
          description: Queued.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Queued' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
        '429': { $ref: '#/components/responses/QueueFull' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/reports/{id}/extend:
    post:
      operationId: extendReport
      summary: Add seeds to a report (every composition on every layout)
      parameters:
        - { $ref: '#/components/parameters/id' }
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/ExtendRequest' }
      responses:
        '202':
          description: Queued.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Queued' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '429': { $ref: '#/components/responses/QueueFull' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/comparisons:
    get:
      operationId: getComparisons
      summary: Team comparison per scenario × detector over stored results
      parameters:
        - { $ref: '#/components/parameters/scenario' }
        - { $ref: '#/components/parameters/detector' }
        - { $ref: '#/components/parameters/batch' }
        - { $ref: '#/components/parameters/version' }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '200':
          description: One group per scenario × detector with results.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Comparisons' }
        '400': { $ref: '#/components/responses/BadRequest' }
  /api/comparisons.csv:
    get:
      operationId: exportComparisons
      summary: The comparison as CSV, one row per group × team
      parameters:
        - { $ref: '#/components/parameters/scenario' }
        - { $ref: '#/components/parameters/detector' }
        - { $ref: '#/components/parameters/batch' }
        - { $ref: '#/components/parameters/version' }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '200':
          description: |
            Header `scenario,detector,team,n,succeeded,success_rate,mean_s,median_s,std_s,ci95_low,ci95_high,mean_search_s,mean_rescue_s,uav_slam_ratio,ratio_ci95_low,ratio_ci95_high,mean_controller_done_s,controller_done_ci95_low,controller_done_ci95_high,rmst_s,rmst_ci95_low,rmst_ci95_high,uav_slam_rmst_difference,rmst_difference_ci95_low,rmst_difference_ci95_high,uav_slam_rmst_ratio,rmst_ratio_ci95_low,rmst_ratio_ci95_high,uav_sooner_a12,a12_ci95_low,a12_ci95_high,protocol,version,scenario_hash,sim_build,layouts,pairs,pair_layouts,drone_first,ground_first,ties,drone_win_rate,win_rate_ci95_low,win_rate_ci95_high,paired_difference_s,paired_difference_ci95_low,paired_difference_ci95_high,paired_ratio,paired_ratio_ci95_low,paired_ratio_ci95_high,warnings,verdict`;
            the paired columns are the group's `paired` section (empty without pairs), `warnings` its codes separated by `;`, `verdict` its sentence;
            empty cells for values that cannot be computed.
          content:
            text/csv:
              schema: { type: string }
        '400': { $ref: '#/components/responses/BadRequest' }
        '429': { $ref: '#/components/responses/Busy' }
  /api/scenarios:
    get:
      operationId: listScenarios
      summary: Built-in and stored scenarios
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '200':
          description: Built-ins first, then stored ones by name.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/ScenarioList' }
    post:
      operationId: createScenario
      summary: Store a custom, validated scenario
      description: >-
        409 `name_taken` for a built-in's or a stored scenario's name, and for a name of the
        form of a generated floor's (`generated-…`, `…-gen-s…`), which the generator gives.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/Scenario' }
      responses:
        '201':
          description: Stored.
          headers:
            Location:
              description: URL of the scenario.
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Scenario' }
          links:
            GetScenario:
              operationId: getScenario
              parameters: { name: '$response.body#/name' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '409': { $ref: '#/components/responses/Conflict' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/scenarios/import:
    post:
      operationId: importScenario
      summary: Import a site (a ROS map, a Webots world, a MovingAI map) and store it as a scenario
      description: |
        The site's files as parts with a file name: one `.wbt` or `.map`, or a ROS
        `map_server` YAML together with the image it names (PGM P5/P2, 8 or 16 bit, or
        PNG; found among the parts by its name, which must be relative and inside the
        upload: the server's file system is never read). Text parts are options. Walls
        become boxes named `wall`, unknown space boxes named `unknown`; the stored scenario
        is used by name in missions, batches (with `layouts`), sweeps and comparisons.
        Refused (422, nothing stored): a file that is not a site, a truncated image,
        dimensions over 4,000,000 cells (refused before allocating), maxval 0 or above
        65535, a missing image or one named outside the upload, thresholds outside [0, 1]
        or crossed, a resolution that is not a finite positive number, a rotated map, a
        world with no floor, a Y-up (R2021 and older) world, unbalanced braces, a `USE` of
        an unknown `DEF`, a map with no free cell or none with room for the start, victims
        inside obstacles, a file without victims and no `victims`. The error's `field` is
        the key, node field or option (`resolution`, `RectangleArena`, `victims`), or
        `file`; its message names the file and line. See docs/sites.md.
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema:
              type: object
              properties:
                file:
                  type: array
                  items: { type: string, format: binary }
                  description: The site's files (parts with a file name).
                victims: { type: integer, minimum: 1, maximum: 100, description: 'Place this many victims by seed on reachable floor instead of the file''s (needed when it has none).' }
                seed: { type: integer, minimum: 0, maximum: 18446744073709551615, default: 0, description: Seed of the placement. }
                name: { type: string, description: 'The scenario''s name (default: the main file''s stem; characters outside [A-Za-z0-9._-] become -).' }
                wall_height: { type: number, exclusiveMinimum: 0, maximum: 50, default: 0.6, description: Height of walls made from occupied cells, m. }
                cell_m: { type: number, exclusiveMinimum: 0, maximum: 100, default: 0.25, description: Cell side of a MovingAI map, m. }
                start: { type: string, description: 'Start point of both robots, `x,y` in m (default: the file''s, or the free point nearest the map''s origin with 0.45 m clearance).' }
      responses:
        '201':
          description: Imported and stored.
          headers:
            Location:
              description: URL of the scenario.
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/ImportedSite' }
          links:
            GetScenario:
              operationId: getScenario
              parameters: { name: '$response.body#/name' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '409': { $ref: '#/components/responses/Conflict' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
  /api/scenarios/{name}:
    get:
      operationId: getScenario
      summary: A scenario's full data
      parameters:
        - name: name
          in: path
          required: true
          schema: { type: string }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '200':
          description: The scenario.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Scenario' }
        '404': { $ref: '#/components/responses/NotFound' }
  /api/generator:
    post:
      operationId: generateScenario
      summary: A floor made by the generator, as a scenario (nothing stored)
      description: |
        The scenario a sweep's `generator` with these parameters runs on: the same content
        and name (`generated-s{seed}-r{rocks}-v{victims}-a{side}`), for a form that
        launches a mission on it inline (`scenario_spec`). Nothing is stored.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/GeneratorRequest' }
      responses:
        '200':
          description: The generated scenario.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Scenario' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Invalid' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /healthz:
    get:
      operationId: healthz
      summary: Liveness and database check
      responses:
        '200':
          description: |
            The text `ok`; or, while database writes fail for a full disk or an I/O error,
            one sentence starting `degraded: ` that says since when and why (the service
            answers reads meanwhile and resumes writing by itself once space is freed, so
            it is still 200: restarting frees no space).
          content:
            text/plain:
              schema: { type: string, pattern: '^(ok|degraded: .+)$' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /metrics:
    get:
      operationId: metrics
      summary: Prometheus metrics (text exposition format 0.0.4)
      description: |
        `sar_queue_depth`, `sar_missions_running`, `sar_workers`,
        `sar_missions_finished_total{outcome}`, `sar_missions_accepted_total`,
        `sar_missions_rejected_total`, `sar_mission_wall_seconds` (histogram),
        `sar_mission_sim_seconds` (histogram), `sar_mission_real_time_factor` (histogram),
        `sar_live_viewers`, `sar_live_lagged_messages_total`.
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '200':
          description: Metrics.
          content:
            text/plain:
              schema: { type: string }
  /openapi.yaml:
    get:
      operationId: openapi
      summary: This document
      responses:
        '200':
          description: This OpenAPI 3.1 document, as YAML.
          content:
            application/yaml:
              schema:
                type: object
                required: [openapi, info, paths, components]
                properties:
                  openapi: { const: 3.1.0 }
                  info: { type: object }
                  paths: { type: object }
                  components: { type: object }
  /api/missions/{id}/recording.mcap:
    get:
      operationId: getMissionRecording
      summary: A finished mission as an MCAP file (Foxglove, Lichtblick)
      description: |
        The mission's frames and events as an MCAP file (zstd chunks, indexed summary):
        channels `/tf`, `/scene`, `/uav/path`, `/ugv/path`, `/slam/grid`, `/events`, `/state`
        with Foxglove's well-known schemas (JSON encoding), and metadata records (scenario,
        options, mission, result); see docs/recordings.md. Written on the first request,
        then served from a cached file. Range requests are answered: `Range: bytes=0-99` gets
        206 with `Content-Range`, a range outside the file 416. Never gzip'd.
      parameters:
        - { $ref: '#/components/parameters/id' }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
        '200':
          description: 'The whole file (`Accept-Ranges: bytes`).'
          content:
            application/octet-stream:
              schema: { type: string, format: binary }
        '206':
          description: The requested byte range, with `Content-Range`.
          content:
            application/octet-stream:
              schema: { type: string, format: binary }
        '400': { $ref: '#/components/responses/BadRequest' }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
        '429': { $ref: '#/components/responses/Busy' }
        '410': { $ref: '#/components/responses/Pruned' }
        '416':
          description: 'The range lies outside the file (`Content-Range: bytes */LENGTH`).'
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Error' }
components:
  parameters:
    id:
      name: id
      in: path
      required: true
      description: A UUID (400 naming `id` otherwise).
      schema: { type: string, format: uuid }
    scenario:
      name: scenario
      in: query
      description: A scenario's name; on the comparisons it also selects the groups of that scenario's layouts (runs on `{scenario}.L…` layouts, grouped under the scenario).
      schema: { type: string }
    team:
      name: team
      in: query
      schema: { $ref: '#/components/schemas/Team' }
    detector:
      name: detector
      in: query
      schema: { $ref: '#/components/schemas/Detector' }
    status:
      name: status
      in: query
      description: A lifecycle status; `succeeded`, the former name of `finished`, is still accepted.
      schema:
        type: string
        enum: [queued, running, finished, failed, cancelled, succeeded]
    batch:
      name: batch
      in: query
      schema: { type: string, format: uuid }
    tag:
      name: tag
      in: query
      description: Only those carrying this tag.
      schema: { $ref: '#/components/schemas/Tag' }
    version:
      name: version
      in: query
      description: The sim-core version whose results are compared; `any` for every version (each in its own groups). Default the running version.
      schema: { type: string, minLength: 1 }
  responses:
    BadRequest:
      description: Malformed JSON, or a bad query or path parameter (named in `field`).
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Error' }
    Unauthorized:
      description: |
        The server runs with `--api-token` and the request lacks `Authorization: Bearer <token>`:
        every mutating request, and with `--private` also reads of `/api/…` and `/metrics`.
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Error' }
    NotFound:
      description: No such resource.
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Error' }
    Conflict:
      description: The request conflicts with the resource's state (`already_finished`, `not_finished`, `name_taken`).
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Error' }
    PayloadTooLarge:
      description: The body exceeds the server's limit (`--max-body-bytes`, default 1 MiB).
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Error' }
    UnsupportedMediaType:
      description: The body is not `application/json`.
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Error' }
    Invalid:
      description: A field has a wrong type, is unknown, missing or out of range (named in `field`).
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Error' }
    QueueFull:
      description: The queue is full; retry after `Retry-After` seconds.
      headers:
        Retry-After:
          schema: { type: integer }
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Error' }
    Busy:
      description: |
        Too many heavy requests (replay frames and events, MCAP recordings, CSV exports) are
        being answered at once (`--max-heavy-requests`, default 4); retry after
        `Retry-After` seconds. Light routes (`GET /api/missions/{id}` and the rest) are not
        limited.
      headers:
        Retry-After:
          schema: { type: integer }
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Error' }
    Pruned:
      description: |
        The recording was deleted by the server's retention policy
        (`--max-recordings-bytes`, `--max-recording-age-s`; code `recording_pruned`); the
        mission's result is kept and its `recording_pruned` is true.
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Error' }
    Unavailable:
      description: Shutting down, or the database is unavailable, locked beyond the busy timeout, or could not write its files (an I/O error; nothing was stored); with `Retry-After`.
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Error' }
    InsufficientStorage:
      description: |
        The disk holding the database (or, for `recording.mcap`, the recordings' folder)
        is full (code `insufficient_storage`): nothing of the request was stored, and
        missions accepted before are kept and run once space is freed. Retry after
        `Retry-After` seconds; `/healthz` says `degraded: …` meanwhile.
      headers:
        Retry-After:
          description: Seconds to wait before trying again.
          schema: { type: integer, minimum: 1 }
      content:
        application/json:
          schema: { $ref: '#/components/schemas/Error' }
  schemas:
    Error:
      type: object
      additionalProperties: false
      required: [error]
      properties:
        error:
          type: object
          additionalProperties: false
          required: [code, message, field]
          properties:
            code:
              type: string
              description: |
                `invalid_json`, `invalid_body`, `invalid_parameter`, `invalid_field`,
                `websocket_required`, `unauthorized`, `not_found`, `method_not_allowed`,
                `timeout`, `already_finished`, `not_finished`, `name_taken`,
                `payload_too_large`, `unsupported_media_type`, `queue_full`, `unavailable`,
                `bad_request`, `internal`.
            message: { type: string }
            field: { type: [string, 'null'] }
    Team:
      type: string
      pattern: '^(uav_ugv|slam_ugv|slam_[2-4]ugv|explorer_ugv|explorer_[2-4]ugv|1uav_[2-4]ugv|[2-4]uav_[1-4]ugv|uav_explorer_ugv|1uav_explorer_[2-4]ugv|[2-4]uav_explorer_[1-4]ugv)$'
      description: |
        A team, by name: the study's `uav_ugv` (one UAV, one drone-guided UGV) and
        `slam_ugv` (one SLAM UGV alone), or a composition `{k}uav_{m}ugv` (k = 1–4 UAVs,
        m = 1–4 drone-guided UGVs) or `slam_{m}ugv` (m = 2–4 SLAM UGVs alone); or the
        strong ground-only baseline (not the study's, issue #25) `explorer_ugv` /
        `explorer_{m}ugv` (m = 2–4): exploring UGVs alone on the study's hardware
        (frontier exploration, whole-image detection, fused estimates; see
        `docs/baselines.md`); or the drone team whose ground robots are that explorer
        (issue #36) `uav_explorer_ugv` / `{k}uav_explorer_{m}ugv` (k = 1–4 UAVs flying and
        reporting as in `uav_ugv`, m = 1–4 explorers driving to the reports and exploring
        on their own while none is pending; names other than 1 + 1 keep both digits).
        Either drone kind is the drone side of a comparison, either ground-only kind the
        other side.
    TeamRequest:
      description: |
        A team by name (`Team`; `1uav_1ugv`, `slam_1ugv`, `explorer_1ugv` and `k+m` are
        read too), or a composition: `uavs` 0–4, `ugvs` 1–4, `ugv_controller`
        `drone_guided` (needs a UAV), `slam` (no UAVs) or `explorer` (with UAVs or
        without), implied by `uavs` (`drone_guided` or `slam`) when absent; e.g.
        `{"uavs": 1, "ugvs": 1, "ugv_controller": "explorer"}` is `uav_explorer_ugv`. A composition without room to
        start every robot clear of obstacles, victims and each other on the scenario is
        refused (422 naming the field).
      oneOf:
        - { $ref: '#/components/schemas/Team' }
        - type: object
          additionalProperties: false
          required: [uavs, ugvs]
          properties:
            uavs: { type: integer, minimum: 1, maximum: 4 }
            ugvs: { type: integer, minimum: 1, maximum: 4 }
            ugv_controller: { enum: [drone_guided, explorer] }
        - type: object
          additionalProperties: false
          required: [uavs, ugvs]
          properties:
            uavs: { const: 0 }
            ugvs: { type: integer, minimum: 1, maximum: 4 }
            ugv_controller: { enum: [slam, explorer] }
    Detector:
      type: string
      enum: [frame, center_pixel, supervisor]
      description: '`supervisor` is an oracle (true positions on any centre-pixel hit).'
    UgvStart:
      type: string
      enum: [on_report, after_search]
    UgvPlanner:
      type: string
      enum: [reference, grid_astar]
      description: '`reference`: the study''s straight drive and blind detours; `grid_astar`: an improvement, A* over the robot''s own IR map (docs/fidelity.md).'
    UavFlight:
      type: string
      enum: [reference, lane]
      description: 'How the UAVs follow their coverage paths. `reference`: the study''s law, which seeks each waypoint and passes it (on a long lane it swings wide of the next lane and flies a straight line from there, metres off the lane on a 64 m site); `lane`: an improvement, a point 3 m ahead on the lane, velocity-damped, stopping at each waypoint (docs/model.md §3.3). Read by teams with UAVs only.'
    Spotting:
      type: string
      enum: [reference, ranged]
      description: '`reference`: a spotted victim is stored 0.15 m ahead of the SLAM robot; `ranged`: an improvement, from the camera image.'
    VisitOrder:
      type: string
      enum: [fifo, nearest]
      description: '`fifo`: the study''s order; `nearest`: an improvement, greedy nearest-first (both teams).'
    ApproachLimit:
      type: [number, 'null']
      exclusiveMinimum: 0
      maximum: 200
      description: The SLAM robot's APPROACH gives up after this many metres; null = no limit, as in the reference. Default 1.0.
    AvoidTimeout:
      type: [number, 'null']
      exclusiveMinimum: 0
      maximum: 3600
      description: A blind detour not reached within this many seconds is given up; null = no timeout, as in the reference. Default 8.
    Outcome:
      type: string
      enum: [success, incomplete, timeout, cancelled]
    MissionStatus:
      type: string
      enum: [queued, running, finished, failed, cancelled]
      description: |
        The job's lifecycle, not a verdict on the mission (that is the result's `outcome`).
        `finished`: the simulation ran to its end and the result is stored, whatever its
        outcome; `failed`: it could not run (`error`); `cancelled`: stopped by a user.
    Timestamp:
      type: string
      format: date-time
      description: RFC 3339, UTC.
    Vec2:
      type: array
      items: { type: number }
      minItems: 2
      maxItems: 2
    Vec3:
      type: array
      items: { type: number }
      minItems: 3
      maxItems: 3
    RadioOptions:
      type: object
      additionalProperties: false
      description: Radio link model. Every field optional in requests.
      properties:
        range_m:
          type: [number, 'null']
          exclusiveMinimum: 0
          description: Maximum range, m; null = unlimited (default).
        latency_steps:
          type: integer
          minimum: 0
          maximum: 125000
          description: Delivery latency in 8 ms steps (default 1).
        loss:
          type: number
          minimum: 0
          maximum: 1
          description: Probability a message is lost (default 0).
    Endurance:
      description: |
        The UAVs' batteries (docs/model.md §3.5; read by teams with UAVs only): `"none"`,
        an unlimited battery (the study's model), or a battery, each member optional in
        requests with the default shown (the DJI Mavic 2 Pro's published 31 min maximum
        flight time, a 20 % reserve, a 120 s swap); answers and stored specs give all of
        them. A UAV returns to its take-off pad when the battery left above the reserve
        falls to its time home, lands, swaps and resumes where it broke off. A value out
        of range is refused naming `endurance.<member>`, and a path whose farthest
        waypoint one battery cannot reach and come back from with the reserve left is
        refused naming `endurance.flight_s`.
      oneOf:
        - const: none
        - type: object
          additionalProperties: false
          properties:
            flight_s:
              type: number
              exclusiveMinimum: 0
              maximum: 21600
              default: 1860
              description: Flight time of a full battery, s.
            reserve_fraction:
              type: number
              minimum: 0
              maximum: 0.9
              default: 0.2
              description: Share of a battery kept for landing.
            swap_s:
              type: number
              minimum: 0
              maximum: 3600
              default: 120
              description: Time on the pad to swap the battery, s.
    BatterySummary:
      type: object
      additionalProperties: false
      description: What a UAV's batteries did (absent with `endurance` `"none"` and for UGVs).
      required: [swaps, batteries, pad_s, min_soc, soc]
      properties:
        swaps: { type: integer, minimum: 0, description: Battery swaps on the pad. }
        batteries: { type: integer, minimum: 1, description: 'Batteries used: the swaps plus the first.' }
        pad_s: { type: number, minimum: 0, description: Time on the pad for the swaps, s. }
        min_soc: { type: number, minimum: 0, maximum: 1, description: The lowest state of charge in flight. }
        soc: { type: number, minimum: 0, maximum: 1, description: State of charge at the end. }
    ExplorerOptions:
      type: object
      additionalProperties: false
      description: |
        The exploring ground robot's own parameters (`explorer_ugv`, `explorer_{m}ugv`; read
        by no other team). In requests every member is optional, with the default shown;
        answers and stored specs give all of them. A value out of range is refused naming
        `explorer.<member>` (docs/baselines.md).
      properties:
        visit:
          enum: [immediate, after_search]
          default: immediate
          description: Rescue as soon as a victim is believed (`immediate`), or after the search (`after_search`).
        cell_m:
          type: number
          minimum: 0.02
          maximum: 0.2
          default: 0.05
          description: Side of a map cell, m.
        seen_range_m:
          type: number
          minimum: 0.3
          maximum: 5.0
          default: 2.0
          description: Floor within this range of the lens counts as seen, m.
        seen_min_m:
          type: number
          minimum: 0.0
          maximum: 1.0
          default: 0.2
          description: Floor nearer than this to the lens is below the image, m (below seen_range_m).
        fov_margin_rad:
          type: number
          minimum: 0.0
          maximum: 0.45
          default: 0.1
          description: Left out of each side of the field of view in the seen layer, rad.
        min_blob_px:
          type: number
          minimum: 1.0
          maximum: 100000.0
          default: 100.0
          description: Smallest green blob that is a victim, reference pixels.
        look_period_s:
          type: number
          minimum: 0.008
          maximum: 2.0
          default: 0.1
          description: The camera looks this often, s.
        map_period_s:
          type: number
          minimum: 0.008
          maximum: 2.0
          default: 0.2
          description: The map (the floor ranges into the occupancy and the seen layer, the IR cones' clearing) is updated from a look this often, s, rounded to a whole number of looks (every look when below look_period_s); the looks between two updates are for detection alone.
        inflation_m:
          type: number
          minimum: 0.0
          maximum: 0.5
          default: 0.12
          description: Obstacle inflation for planning, m.
        gate_chi2:
          type: number
          minimum: 0.1
          maximum: 100.0
          default: 9.21
          description: Association and merge gate (chi-squared, 2 dof).
        min_sightings:
          type: integer
          minimum: 1
          maximum: 100
          default: 2
          description: Sightings before an estimate is driven to (believed once also localised within 0.125 m).
        bearing_sigma_rad:
          type: number
          minimum: 0.001
          maximum: 1.0
          default: 0.03
          description: Standard deviation of a blob's bearing, rad.
        range_sigma_frac:
          type: number
          minimum: 0.01
          maximum: 2.0
          default: 0.25
          description: Standard deviation of a sighting's range prior, fraction of its range interval's width.
        extent_sigma_m:
          type: number
          minimum: 0.0
          maximum: 1.0
          default: 0.05
          description: Size term added to the standard deviation across the ray, m.
        near_edge_offset_m:
          type: number
          minimum: 0.0
          maximum: 0.5
          default: 0.04
          description: The farthest a victim can be is this much past its lowest green row's ground point, m.
        bearing_prior_m:
          type: number
          minimum: 0.1
          maximum: 5.0
          default: 0.6
          description: Range prior of a sighting without a range interval, m.
        bearing_prior_sigma_m:
          type: number
          minimum: 0.1
          maximum: 10.0
          default: 1.0
          description: Its standard deviation, m.
        min_frontier_cells:
          type: integer
          minimum: 1
          maximum: 1000
          default: 3
          description: Smaller frontier clusters are ignored.
        cost_offset_m:
          type: number
          minimum: 0.01
          maximum: 100.0
          default: 0.5
          description: Utility = gain / (path cost + this), m.
        replan_s:
          type: number
          minimum: 0.1
          maximum: 60.0
          default: 2.0
          description: Replan at least this often, s.
        replan_min_s:
          type: number
          minimum: 0.0
          maximum: 60.0
          default: 0.5
          description: Event-driven replans at most this often, s.
        stuck_s:
          type: number
          minimum: 1.0
          maximum: 600.0
          default: 15.0
          description: A goal without progress for this long is given up, s.
        visit_tolerance_m:
          type: number
          minimum: 0.02
          maximum: 0.25
          default: 0.05
          description: A victim is visited this close to its estimate, m.
    ScenarioName:
      type: string
      pattern: '^[A-Za-z0-9._-]{1,64}$'
      description: |
        A built-in or stored scenario (422 naming the field when there is none by that
        name: which names exist is state, not schema).
    MissionRequest:
      type: object
      additionalProperties: false
      required: [team]
      description: |
        Exactly one of `scenario` and `scenario_spec`. An optional field that is null is
        taken as absent, except `approach_limit_m` and `avoid_timeout_s`, where null means no
        limit (the reference's) and absence the default.
      oneOf:
        - { required: [scenario], properties: { scenario: { type: string }, scenario_spec: { type: 'null' } } }
        - { required: [scenario_spec], properties: { scenario: { type: 'null' }, scenario_spec: { type: object } } }
      properties:
        scenario:
          anyOf: [{ $ref: '#/components/schemas/ScenarioName' }, { type: 'null' }]
        scenario_spec:
          anyOf: [{ $ref: '#/components/schemas/Scenario' }, { type: 'null' }]
          description: |
            An inline scenario, validated like a stored one; its `name` may not be that of
            another built-in or stored scenario with different content (422).
        team: { $ref: '#/components/schemas/TeamRequest' }
        detector:
          anyOf: [{ $ref: '#/components/schemas/Detector' }, { type: 'null' }]
        ugv_start:
          anyOf: [{ $ref: '#/components/schemas/UgvStart' }, { type: 'null' }]
        seed:
          type: [integer, 'null']
          minimum: 0
          maximum: 18446744073709551615
          description: Random below 2^53 when absent, and stored.
        noise: { type: [boolean, 'null'], default: true, description: 'Seeded sensor noise: on by default (the study''s protocol: Webots always applies it).' }
        field_noise:
          anyOf: [{ $ref: '#/components/schemas/FieldNoise' }, { type: 'null' }]
          description: 'Field noise beyond the sensors (default: all three sources on; acting only with `noise` on).'
        sensor_noise:
          anyOf: [{ $ref: '#/components/schemas/SensorNoise' }, { type: 'null' }]
          description: 'Which sensor-noise sources act (default: all four; acting only with `noise` on).'
        time_limit_s: { type: [number, 'null'], exclusiveMinimum: 0, maximum: 21600, default: 600 }
        pace:
          type: [number, 'null']
          exclusiveMinimum: 0
          maximum: 1000
          description: Real-time factor for watching (1 = real time); absent = as fast as possible.
        frame_rate_hz:
          type: [number, 'null']
          minimum: 0
          maximum: 125
          description: Frame rate of the recording; default the server's `--frame-rate` (10); 0 records none (no replay, no MCAP; the result, events and comparisons as usual). With `time_limit_s` it must fit the recording budget (`--max-frames-per-mission`; see `createMission`), else 422 naming this field.
        radio:
          anyOf: [{ $ref: '#/components/schemas/RadioOptions' }, { type: 'null' }]
        ugv_planner:
          anyOf: [{ $ref: '#/components/schemas/UgvPlanner' }, { type: 'null' }]
        spotting:
          anyOf: [{ $ref: '#/components/schemas/Spotting' }, { type: 'null' }]
        visit_order:
          anyOf: [{ $ref: '#/components/schemas/VisitOrder' }, { type: 'null' }]
        approach_limit_m:
          $ref: '#/components/schemas/ApproachLimit'
        avoid_timeout_s:
          $ref: '#/components/schemas/AvoidTimeout'
        share_sightings:
          type: [boolean, 'null']
          default: true
          description: SLAM teams of several UGVs radio the victims they store, and a robot does not store one a teammate reported.
        explorer:
          anyOf: [{ $ref: '#/components/schemas/ExplorerOptions' }, { type: 'null' }]
        endurance:
          anyOf: [{ $ref: '#/components/schemas/Endurance' }, { type: 'null' }]
        uav_flight:
          anyOf: [{ $ref: '#/components/schemas/UavFlight' }, { type: 'null' }]
    MissionSpec:
      type: object
      additionalProperties: false
      description: The normalised request, every default filled in.
      required: [scenario, team, detector, ugv_start, seed, noise, time_limit_s, frame_rate_hz, radio, ugv_planner, spotting, visit_order, approach_limit_m, avoid_timeout_s, pace]
      properties:
        scenario: { type: string }
        team: { $ref: '#/components/schemas/Team' }
        detector: { $ref: '#/components/schemas/Detector' }
        ugv_start: { $ref: '#/components/schemas/UgvStart' }
        seed: { type: integer, minimum: 0 }
        noise: { type: boolean }
        field_noise: { $ref: '#/components/schemas/FieldNoise' }
        sensor_noise: { $ref: '#/components/schemas/SensorNoise' }
        time_limit_s: { type: number }
        frame_rate_hz: { type: number }
        radio: { $ref: '#/components/schemas/RadioOptionsFull' }
        ugv_planner: { $ref: '#/components/schemas/UgvPlanner' }
        spotting: { $ref: '#/components/schemas/Spotting' }
        visit_order: { $ref: '#/components/schemas/VisitOrder' }
        approach_limit_m: { $ref: '#/components/schemas/ApproachLimit' }
        avoid_timeout_s: { $ref: '#/components/schemas/AvoidTimeout' }
        share_sightings: { type: boolean }
        explorer: { $ref: '#/components/schemas/ExplorerOptions' }
        endurance: { $ref: '#/components/schemas/Endurance' }
        uav_flight: { $ref: '#/components/schemas/UavFlight' }
        pace: { type: [number, 'null'] }
    RadioOptionsFull:
      type: object
      additionalProperties: false
      required: [range_m, latency_steps, loss]
      properties:
        range_m: { type: [number, 'null'] }
        latency_steps: { type: integer, minimum: 0 }
        loss: { type: number }
    Progress:
      type: object
      additionalProperties: false
      required: [sim_time_s, fraction]
      properties:
        sim_time_s: { type: number, minimum: 0 }
        fraction: { type: number, minimum: 0, maximum: 1 }
    Mission:
      type: object
      additionalProperties: false
      required: [id, batch_id, status, scenario, team, detector, seed, inline_scenario, request, progress, attempts, cancel_requested, created_at, started_at, finished_at, error, result, recording_pruned]
      properties:
        id: { type: string, format: uuid }
        batch_id: { type: [string, 'null'], format: uuid }
        status: { $ref: '#/components/schemas/MissionStatus' }
        scenario: { type: string }
        team: { $ref: '#/components/schemas/Team' }
        detector: { $ref: '#/components/schemas/Detector' }
        seed: { type: integer, minimum: 0 }
        inline_scenario: { type: boolean, description: The scenario came inline (`scenario_spec`). }
        request: { $ref: '#/components/schemas/MissionSpec' }
        progress: { $ref: '#/components/schemas/Progress' }
        attempts: { type: integer, minimum: 0, description: Worker starts (more than 1 after a restart re-ran it). }
        cancel_requested: { type: boolean }
        created_at: { $ref: '#/components/schemas/Timestamp' }
        started_at:
          oneOf:
            - { $ref: '#/components/schemas/Timestamp' }
            - { type: 'null' }
        finished_at:
          oneOf:
            - { $ref: '#/components/schemas/Timestamp' }
            - { type: 'null' }
        error: { type: [string, 'null'] }
        result:
          oneOf:
            - { $ref: '#/components/schemas/MissionResult' }
            - { type: 'null' }
        recording_pruned:
          type: boolean
          description: The retention policy deleted its recorded frames (its result stays; `…/frames`, `…/events` and `…/recording.mcap` answer 410).
    MissionList:
      type: object
      additionalProperties: false
      required: [missions, next]
      properties:
        missions:
          type: array
          items: { $ref: '#/components/schemas/Mission' }
        next:
          type: [string, 'null']
          description: Cursor of the next (older) page; null on the last page.
    MissionBrief:
      type: object
      additionalProperties: false
      required: [id, scenario, team, detector, seed, status, outcome, mission_time_s]
      properties:
        id: { type: string, format: uuid }
        scenario: { type: string }
        team: { $ref: '#/components/schemas/Team' }
        detector: { $ref: '#/components/schemas/Detector' }
        seed: { type: integer, minimum: 0 }
        status: { $ref: '#/components/schemas/MissionStatus' }
        outcome:
          oneOf:
            - { $ref: '#/components/schemas/Outcome' }
            - { type: 'null' }
        mission_time_s: { type: [number, 'null'] }
        point: { type: integer, minimum: 0, description: A sweep's mission only - its grid point. }
        retry_of: { type: string, format: uuid, description: A retry only - the attempt it replaces. }
    LayoutsRequest:
      type: object
      additionalProperties: false
      required: [count]
      properties:
        count: { type: integer, minimum: 1, maximum: 1000 }
        rocks:
          type: [array, 'null']
          description: 'Rocks per layout, [low, high] inclusive (default [4, 12]).'
          minItems: 2
          maxItems: 2
          items: { type: integer, minimum: 0, maximum: 5000 }
        victims:
          type: [array, 'null']
          description: 'Victims per layout, [low, high] inclusive, at least 1 (default: the scenario''s count).'
          minItems: 2
          maxItems: 2
          items: { type: integer, minimum: 1, maximum: 1000 }
        seed: { type: [integer, 'null'], minimum: 0, maximum: 18446744073709551615, description: 'Seed of the draws (default 0).' }
        arena_size_m: { type: [number, 'null'], minimum: 2, maximum: 128, description: 'A square floor of this side, m, kept at the scenario''s north-west corner (its start poses and take-off pad; boxes off the floor dropped; waypoints generated from the new arena).' }
        rocks_per_m2: { type: [number, 'null'], minimum: 0, maximum: 100, description: 'Rocks per m² of the floor instead of `rocks` (not both): every layout the same rounded count. The floor is the whole arena when it is open (rocks alone); on a floor with walls (an imported site) the floor the ground robot can reach from its start.' }
        victims_per_100m2: { type: [number, 'null'], minimum: 0, maximum: 100, description: 'Victims per 100 m² of the floor instead of `victims` (not both): rounded, at least one; the floor counted as for `rocks_per_m2`.' }
    BatchRequest:
      type: object
      additionalProperties: false
      description: |
        Exactly one of `scenario` and `scenarios`; exactly one of `seeds` and `count`
        (`seed_start` only with `count`). An optional field that is null is taken as
        absent. Beyond what the schema states: the batch expands into at most 10,000
        missions (scenarios × teams × seeds), `seed_start + count - 1` fits in 64 bits,
        and `max_count` is at least the number of first seeds and at most 10,000 / (scenarios
        × teams) (422 naming `seeds`, `count`, `seed_start` or `max_count` otherwise).
      allOf:
        - { $ref: '#/components/schemas/UntilRule' }
        - oneOf:
            - { required: [scenario], properties: { scenario: { type: string }, scenarios: { type: 'null' } } }
            - { required: [scenarios], properties: { scenario: { type: 'null' }, scenarios: { type: array } } }
        - oneOf:
            - { required: [seeds], properties: { seeds: { type: array }, count: { type: 'null' }, seed_start: { type: 'null' } } }
            - { required: [count], properties: { seeds: { type: 'null' }, count: { type: integer } } }
      properties:
        scenario:
          anyOf: [{ $ref: '#/components/schemas/ScenarioName' }, { type: 'null' }]
        scenarios:
          type: [array, 'null']
          minItems: 1
          maxItems: 10000
          uniqueItems: true
          items: { $ref: '#/components/schemas/ScenarioName' }
        teams:
          type: [array, 'null']
          minItems: 1
          uniqueItems: true
          items: { $ref: '#/components/schemas/TeamRequest' }
          default: [uav_ugv, slam_ugv]
          description: |
            Each team once. A team may be spelt in more than one way (`slam_4ugv` and
            `{"uavs": 0, "ugvs": 4}`, `uav_ugv` and `1uav_1ugv` or `{"uavs": 1, "ugvs": 1}`):
            those are one team, so listing two spellings of it is a team listed twice,
            refused with 422 naming the second (`teams[i]`), although the items differ as
            JSON.
        detector:
          anyOf: [{ $ref: '#/components/schemas/Detector' }, { type: 'null' }]
        ugv_start:
          anyOf: [{ $ref: '#/components/schemas/UgvStart' }, { type: 'null' }]
        noise: { type: [boolean, 'null'] }
        field_noise:
          anyOf: [{ $ref: '#/components/schemas/FieldNoise' }, { type: 'null' }]
          description: 'Field noise beyond the sensors (default: all three sources on; acting only with `noise` on).'
        sensor_noise:
          anyOf: [{ $ref: '#/components/schemas/SensorNoise' }, { type: 'null' }]
          description: 'Which sensor-noise sources act (default: all four; acting only with `noise` on).'
        time_limit_s: { type: [number, 'null'], exclusiveMinimum: 0, maximum: 21600 }
        frame_rate_hz: { type: [number, 'null'], minimum: 0, maximum: 125, description: '0 records none. With `time_limit_s` each mission must fit the per-mission budget and all together the per-batch budget (see `createBatch`), else 422 naming this field.' }
        radio:
          anyOf: [{ $ref: '#/components/schemas/RadioOptions' }, { type: 'null' }]
        ugv_planner:
          anyOf: [{ $ref: '#/components/schemas/UgvPlanner' }, { type: 'null' }]
        spotting:
          anyOf: [{ $ref: '#/components/schemas/Spotting' }, { type: 'null' }]
        visit_order:
          anyOf: [{ $ref: '#/components/schemas/VisitOrder' }, { type: 'null' }]
        approach_limit_m:
          $ref: '#/components/schemas/ApproachLimit'
        avoid_timeout_s:
          $ref: '#/components/schemas/AvoidTimeout'
        share_sightings:
          type: [boolean, 'null']
          default: true
          description: SLAM teams of several UGVs radio the victims they store, and a robot does not store one a teammate reported.
        explorer:
          anyOf: [{ $ref: '#/components/schemas/ExplorerOptions' }, { type: 'null' }]
        endurance:
          anyOf: [{ $ref: '#/components/schemas/Endurance' }, { type: 'null' }]
        uav_flight:
          anyOf: [{ $ref: '#/components/schemas/UavFlight' }, { type: 'null' }]
        layouts:
          description: |
            Run every team on this many layouts of each scenario's floor, with the same seeds
            (the study's design). A layout keeps the scenario's arena, walls, boxes and start
            poses and draws its rocks and victims anew (counts uniform in the ranges,
            postures as the generator draws them); only layouts where the ground robot can
            reach every victim count (a rejected draw is redrawn deterministically). Layout
            `i` is a function of the scenario, these parameters and `i`, and is stored with
            its missions as an inline scenario named `{scenario}.L{8 hex}.{i}`;
            `GET /api/batches/{id}/layouts/{index}` answers it. The batch's missions are
            scenarios × layouts × teams × seeds.
          anyOf: [{ $ref: '#/components/schemas/LayoutsRequest' }, { type: 'null' }]
        seeds:
          type: [array, 'null']
          minItems: 1
          maxItems: 10000
          uniqueItems: true
          items: { type: integer, minimum: 0, maximum: 18446744073709551615 }
        seed_start: { type: [integer, 'null'], minimum: 0, maximum: 18446744073709551615, default: 0 }
        count: { type: [integer, 'null'], minimum: 1, maximum: 10000 }
        until_ci_half_width: { $ref: '#/components/schemas/UntilHalfWidth' }
        max_count: { type: [integer, 'null'], minimum: 1, maximum: 10000, description: With `until_ci_half_width` - seeds at the most. }
        tags: { $ref: '#/components/schemas/TagsOrNull' }
        note: { $ref: '#/components/schemas/NoteOrNull' }
    UntilRule:
      description: '`until_ci_half_width` and `max_count` come together (both numbers) or not at all (absent or null).'
      anyOf:
        - properties: { until_ci_half_width: { type: 'null' }, max_count: { type: 'null' } }
        - required: [until_ci_half_width, max_count]
          properties: { until_ci_half_width: { type: number }, max_count: { type: integer } }
    UntilHalfWidth:
      type: [number, 'null']
      exclusiveMinimum: 0
      description: Add seeds (as many as at first, whenever all missions have ended) until the widest half-width of the RMST ratio's 95 % CI, `(high - low) / 2`, is at most this.
    Tag:
      type: string
      pattern: '^[A-Za-z0-9_.:/+-]([A-Za-z0-9_.:/+ -]{0,62}[A-Za-z0-9_.:/+-])?$'
      description: 1 to 64 ASCII letters, digits, inner spaces and `_.:/+-`.
    Tags:
      type: array
      maxItems: 20
      uniqueItems: true
      items: { $ref: '#/components/schemas/Tag' }
    TagsOrNull:
      anyOf: [{ $ref: '#/components/schemas/Tags' }, { type: 'null' }]
    Note:
      type: string
      maxLength: 10000
    NoteOrNull:
      anyOf: [{ $ref: '#/components/schemas/Note' }, { type: 'null' }]
    BatchSpec:
      type: object
      additionalProperties: false
      required: [scenarios, teams, detector, ugv_start, noise, time_limit_s, frame_rate_hz, radio, ugv_planner, spotting, visit_order, approach_limit_m, avoid_timeout_s, seeds]
      properties:
        scenarios: { type: array, items: { type: string } }
        teams: { type: array, items: { $ref: '#/components/schemas/Team' } }
        detector: { $ref: '#/components/schemas/Detector' }
        ugv_start: { $ref: '#/components/schemas/UgvStart' }
        noise: { type: boolean }
        field_noise: { $ref: '#/components/schemas/FieldNoise' }
        sensor_noise: { $ref: '#/components/schemas/SensorNoise' }
        time_limit_s: { type: number }
        frame_rate_hz: { type: number }
        radio: { $ref: '#/components/schemas/RadioOptionsFull' }
        ugv_planner: { $ref: '#/components/schemas/UgvPlanner' }
        spotting: { $ref: '#/components/schemas/Spotting' }
        visit_order: { $ref: '#/components/schemas/VisitOrder' }
        approach_limit_m: { $ref: '#/components/schemas/ApproachLimit' }
        avoid_timeout_s: { $ref: '#/components/schemas/AvoidTimeout' }
        share_sightings: { type: boolean }
        explorer: { $ref: '#/components/schemas/ExplorerOptions' }
        endurance: { $ref: '#/components/schemas/Endurance' }
        uav_flight: { $ref: '#/components/schemas/UavFlight' }
        layouts:
          type: object
          additionalProperties: false
          required: [count, rocks, victims, seed]
          description: Present when the batch runs on layouts.
          properties:
            count: { type: integer, minimum: 1 }
            rocks: { type: array, items: { type: integer, minimum: 0 } }
            victims:
              type: [array, 'null']
              items: { type: integer, minimum: 1 }
              description: Null, each scenario's own victim count.
            seed: { type: integer, minimum: 0 }
        seeds: { type: array, items: { type: integer, minimum: 0 } }
        until_ci_half_width: { type: number, exclusiveMinimum: 0 }
        max_count: { type: integer, minimum: 1 }
        until_step: { type: integer, minimum: 1, description: Seeds added at a time (as many as at first). }
    BatchAccepted:
      type: object
      additionalProperties: false
      required: [id, created_at, request, tags, note, mission_count, missions]
      properties:
        id: { type: string, format: uuid }
        created_at: { $ref: '#/components/schemas/Timestamp' }
        request: { $ref: '#/components/schemas/BatchSpec' }
        tags: { $ref: '#/components/schemas/Tags' }
        note: { $ref: '#/components/schemas/Note' }
        mission_count: { type: integer, minimum: 1 }
        missions:
          type: array
          items: { $ref: '#/components/schemas/MissionBrief' }
    StatusCounts:
      type: object
      additionalProperties: false
      required: [queued, running, finished, failed, cancelled]
      properties:
        queued: { type: integer, minimum: 0 }
        running: { type: integer, minimum: 0 }
        finished: { type: integer, minimum: 0 }
        failed: { type: integer, minimum: 0 }
        cancelled: { type: integer, minimum: 0 }
    Batch:
      type: object
      additionalProperties: false
      required: [id, created_at, request, tags, note, mission_count, counts, progress, done, missions, comparison, precision, team_sizes]
      description: Counts, progress and statistics read the missions that no retry replaces; `missions` lists every attempt.
      properties:
        id: { type: string, format: uuid }
        created_at: { $ref: '#/components/schemas/Timestamp' }
        request: { $ref: '#/components/schemas/BatchSpec' }
        tags: { $ref: '#/components/schemas/Tags' }
        note: { $ref: '#/components/schemas/Note' }
        mission_count: { type: integer, minimum: 0 }
        counts: { $ref: '#/components/schemas/StatusCounts' }
        progress: { type: number, minimum: 0, maximum: 1, description: Ended missions / all. }
        done: { type: boolean }
        missions:
          type: array
          items: { $ref: '#/components/schemas/MissionBrief' }
        comparison:
          type: array
          items: { $ref: '#/components/schemas/ComparisonGroup' }
        precision:
          type: array
          items: { $ref: '#/components/schemas/Precision' }
        team_sizes:
          type: array
          description: A batch over team compositions (more than the study's two teams, or any team of several robots) - per scenario content and version, every team side by side, each against the first listed; empty otherwise.
          items: { $ref: '#/components/schemas/TeamSizes' }
    TeamSizes:
      type: object
      additionalProperties: false
      required: [scenario, scenario_hash, version, sim_build, reference, teams]
      properties:
        scenario: { type: string }
        scenario_hash: { type: string }
        version: { type: string }
        sim_build: { type: string, description: "The build of the simulation code of the runs (`MissionResult.sim_build`)." }
        reference: { $ref: '#/components/schemas/Team' }
        teams:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [team, n, succeeded, success_rate, success_ci95, rmst_s, rmst_ci95, rmst_vs_reference, mean_robot_seconds, mean_duplicate_visits]
            properties:
              team: { $ref: '#/components/schemas/Team' }
              n: { type: integer, minimum: 0 }
              succeeded: { type: integer, minimum: 0 }
              success_rate: { type: [number, 'null'], minimum: 0, maximum: 1 }
              success_ci95:
                oneOf: [{ $ref: '#/components/schemas/Interval' }, { type: 'null' }]
              rmst_s: { type: [number, 'null'] }
              rmst_ci95:
                oneOf: [{ $ref: '#/components/schemas/Interval' }, { type: 'null' }]
              rmst_vs_reference:
                oneOf: [{ $ref: '#/components/schemas/RmstComparison' }, { type: 'null' }]
              mean_robot_seconds: { type: [number, 'null'] }
              mean_duplicate_visits: { type: [number, 'null'] }
    Precision:
      type: object
      additionalProperties: false
      required: [seeds, half_width]
      description: '"Have I run enough seeds?" - the widest half-width of the RMST ratio''s 95 % CI over the groups (points) counting the first `seeds` seeds: at 2 to 10 seeds, then about a quarter more each step, and all.'
      properties:
        seeds: { type: integer, minimum: 1 }
        half_width: { type: [number, 'null'], description: Null while a group has no RMST ratio. }
    BatchList:
      type: object
      additionalProperties: false
      required: [items]
      properties:
        items:
          type: array
          items: { $ref: '#/components/schemas/BatchListItem' }
    BatchListItem:
      type: object
      additionalProperties: false
      required: [id, kind, created_at, tags, note, mission_count, counts, progress, done]
      properties:
        id: { type: string, format: uuid }
        kind: { type: string, enum: [batch, sweep, report] }
        created_at: { $ref: '#/components/schemas/Timestamp' }
        tags: { $ref: '#/components/schemas/Tags' }
        note: { $ref: '#/components/schemas/Note' }
        mission_count: { type: integer, minimum: 0 }
        counts: { $ref: '#/components/schemas/StatusCounts' }
        progress: { type: number, minimum: 0, maximum: 1 }
        done: { type: boolean }
    BatchCancel:
      type: object
      additionalProperties: false
      required: [cancelled, stopping]
      properties:
        cancelled: { type: integer, minimum: 0, description: Queued missions cancelled. }
        stopping: { type: integer, minimum: 0, description: Running missions asked to stop. }
    Queued:
      type: object
      additionalProperties: false
      required: [queued, seeds]
      properties:
        queued: { type: integer, minimum: 1, description: Missions queued. }
        seeds: { type: array, items: { type: integer, minimum: 0 }, description: Seeds added (empty for a retry). }
    ExtendRequest:
      type: object
      additionalProperties: false
      description: Exactly one of `seeds` and `count`.
      oneOf:
        - { required: [seeds], properties: { seeds: { type: array }, count: { type: 'null' } } }
        - { required: [count], properties: { seeds: { type: 'null' }, count: { type: integer } } }
      properties:
        seeds:
          type: [array, 'null']
          minItems: 1
          maxItems: 100000
          uniqueItems: true
          items: { type: integer, minimum: 0, maximum: 18446744073709551615 }
        count: { type: [integer, 'null'], minimum: 1, maximum: 100000 }
    AnnotateRequest:
      type: object
      additionalProperties: false
      minProperties: 1
      description: What is given replaces what was (at least one of the two, not null).
      properties:
        tags: { $ref: '#/components/schemas/Tags' }
        note: { $ref: '#/components/schemas/Note' }
    Annotations:
      type: object
      additionalProperties: false
      required: [id, tags, note]
      properties:
        id: { type: string, format: uuid }
        tags: { $ref: '#/components/schemas/Tags' }
        note: { $ref: '#/components/schemas/Note' }
    SweepAxisName:
      type: string
      enum: [approach_limit_m, avoid_timeout_s, detector, endurance, endurance.flight_s, endurance.reserve_fraction, endurance.swap_s, explorer.bearing_prior_m, explorer.bearing_prior_sigma_m, explorer.bearing_sigma_rad, explorer.cell_m, explorer.cost_offset_m, explorer.extent_sigma_m, explorer.fov_margin_rad, explorer.gate_chi2, explorer.inflation_m, explorer.look_period_s, explorer.map_period_s, explorer.min_blob_px, explorer.min_frontier_cells, explorer.min_sightings, explorer.near_edge_offset_m, explorer.range_sigma_frac, explorer.replan_min_s, explorer.replan_s, explorer.seen_min_m, explorer.seen_range_m, explorer.stuck_s, explorer.visit, explorer.visit_tolerance_m, field_noise.camera, field_noise.gusts, field_noise.tracks, generator.arena_size_m, generator.rocks, generator.rocks_per_m2, generator.seed, generator.victims, generator.victims_per_100m2, layouts.arena_size_m, layouts.count, layouts.rocks, layouts.rocks_per_m2, layouts.seed, layouts.victims, layouts.victims_per_100m2, noise, radio.latency_steps, radio.loss, radio.range_m, scenario, sensor_noise.compass, sensor_noise.gps, sensor_noise.imu, sensor_noise.ir, share_sightings, spotting, time_limit_s, uav_flight, uavs, ugv_controller, ugv_planner, ugv_start, ugvs, visit_order]
    AxisRange:
      type: object
      additionalProperties: false
      required: [from, to, step]
      description: '`from, from + step, ...` up to `to` (inclusive within a millionth of a step; `to` at least `from`), each value rounded to 12 significant digits; integral bounds and step give integers. At most 10,000 values.'
      properties:
        from: { type: number }
        to: { type: number }
        step: { type: number, exclusiveMinimum: 0 }
    GeneratorRequest:
      type: object
      additionalProperties: false
      description: A scenario made by sim-core's generator (seeded rocks and victims that overlap nothing), sent inline with the missions and named `generated-s{seed}-r{rocks}-v{victims}-a{side}` (or `{scenario}-gen-s{seed}-r{rocks}-v{victims}` filling a named scenario's floor; given `arena_size_m` as well, the floor is the generator's own of that side and is named `generated-…-a{side}` like one without a scenario, so one content has one name).
      properties:
        seed: { type: [integer, 'null'], minimum: 0, maximum: 18446744073709551615, default: 0 }
        rocks: { type: [integer, 'null'], minimum: 0, maximum: 5000, default: 10 }
        victims: { type: [integer, 'null'], minimum: 1, maximum: 1000, default: 3 }
        arena_size_m: { type: [number, 'null'], minimum: 2, maximum: 128, description: Side of the square floor, m (default the study's 4 × 4 m). }
        rocks_per_m2: { type: [number, 'null'], minimum: 0, maximum: 100, description: 'Rocks per m² of the floor instead of `rocks` (not both), rounded to a whole rock; at most 5,000 rocks.' }
        victims_per_100m2: { type: [number, 'null'], minimum: 0, maximum: 100, description: 'Victims per 100 m² of the floor instead of `victims` (not both), rounded, at least one.' }
    SweepBase:
      type: object
      additionalProperties: false
      description: |
        A mission request without `team`, `seed`, `pace` and `scenario_spec`: a `scenario`,
        or `generator` parameters, or both (the generator then fills that scenario's floor,
        with as many victims unless told), given here or by an axis (`scenario`,
        `generator.*`). Every field as in `MissionRequest`; a point is the base with its axis
        values set.
      properties:
        scenario:
          anyOf: [{ $ref: '#/components/schemas/ScenarioName' }, { type: 'null' }]
        generator:
          anyOf: [{ $ref: '#/components/schemas/GeneratorRequest' }, { type: 'null' }]
        layouts:
          description: Run every team on this many layouts of each point's scenario floor, with the same seeds (as a batch's `layouts`); its members are axes (`layouts.count`, `layouts.rocks`, `layouts.victims`, `layouts.seed`).
          anyOf: [{ $ref: '#/components/schemas/LayoutsRequest' }, { type: 'null' }]
        detector:
          anyOf: [{ $ref: '#/components/schemas/Detector' }, { type: 'null' }]
        ugv_start:
          anyOf: [{ $ref: '#/components/schemas/UgvStart' }, { type: 'null' }]
        noise: { type: [boolean, 'null'] }
        field_noise:
          anyOf: [{ $ref: '#/components/schemas/FieldNoise' }, { type: 'null' }]
          description: 'Field noise beyond the sensors (default: all three sources on; acting only with `noise` on).'
        sensor_noise:
          anyOf: [{ $ref: '#/components/schemas/SensorNoise' }, { type: 'null' }]
          description: 'Which sensor-noise sources act (default: all four; acting only with `noise` on).'
        time_limit_s: { type: [number, 'null'], exclusiveMinimum: 0, maximum: 21600 }
        frame_rate_hz: { type: [number, 'null'], minimum: 0, maximum: 125, description: '0 records none.' }
        radio:
          anyOf: [{ $ref: '#/components/schemas/RadioOptions' }, { type: 'null' }]
        ugv_planner:
          anyOf: [{ $ref: '#/components/schemas/UgvPlanner' }, { type: 'null' }]
        spotting:
          anyOf: [{ $ref: '#/components/schemas/Spotting' }, { type: 'null' }]
        visit_order:
          anyOf: [{ $ref: '#/components/schemas/VisitOrder' }, { type: 'null' }]
        approach_limit_m:
          $ref: '#/components/schemas/ApproachLimit'
        avoid_timeout_s:
          $ref: '#/components/schemas/AvoidTimeout'
        share_sightings:
          type: [boolean, 'null']
          default: true
          description: SLAM teams of several UGVs radio the victims they store, and a robot does not store one a teammate reported.
        explorer:
          anyOf: [{ $ref: '#/components/schemas/ExplorerOptions' }, { type: 'null' }]
        endurance:
          anyOf: [{ $ref: '#/components/schemas/Endurance' }, { type: 'null' }]
        uav_flight:
          anyOf: [{ $ref: '#/components/schemas/UavFlight' }, { type: 'null' }]
    SweepRequest:
      type: object
      additionalProperties: false
      required: [base]
      description: |
        A base request, axes, teams (default both) and exactly one of `seeds` and `count`
        (`seed_start` only with `count`). An optional field that is null is taken as
        absent. Beyond what the schema states: each axis value must be valid for its field
        (422 naming `axes.<axis>`), list values are distinct, a range's `to` is at least its
        `from`, the grid has at most 10,000 points and the sweep at most 100,000 missions
        (points × teams × seeds), and `max_count` is at least the first seeds.
      allOf:
        - { $ref: '#/components/schemas/UntilRule' }
        - oneOf:
            - { required: [seeds], properties: { seeds: { type: array }, count: { type: 'null' }, seed_start: { type: 'null' } } }
            - { required: [count], properties: { seeds: { type: 'null' }, count: { type: integer } } }
      properties:
        base: { $ref: '#/components/schemas/SweepBase' }
        axes:
          type: [object, 'null']
          description: Axis name → a list of values (at least one) or a range. `uavs` and `ugvs` set the teams' sizes at each point; `ugv_controller` (`slam` or `explorer`) what the ground-only team's robots run at each point (the drone team unchanged), so one sweep compares the drone team with both ground baselines; `layouts.*` and `explorer.*` set members of those objects.
          propertyNames: { $ref: '#/components/schemas/SweepAxisName' }
          additionalProperties:
            oneOf:
              - { type: array, minItems: 1, maxItems: 10000 }
              - { $ref: '#/components/schemas/AxisRange' }
        teams:
          type: [array, 'null']
          minItems: 1
          uniqueItems: true
          description: Any compositions of either kind (e.g. `uav_ugv`, `explorer_ugv`, `explorer_2ugv`); no two may be one composition at a point (422 naming `teams[i]`).
          items: { $ref: '#/components/schemas/Team' }
        reference:
          description: The team every other team is compared with (one of `teams`, else 422 naming `reference`); default the first drone team, else the first team.
          oneOf: [{ $ref: '#/components/schemas/Team' }, { type: 'null' }]
        seeds:
          type: [array, 'null']
          minItems: 1
          maxItems: 100000
          uniqueItems: true
          items: { type: integer, minimum: 0, maximum: 18446744073709551615 }
        seed_start: { type: [integer, 'null'], minimum: 0, maximum: 18446744073709551615, default: 0 }
        count: { type: [integer, 'null'], minimum: 1, maximum: 100000 }
        until_ci_half_width: { $ref: '#/components/schemas/UntilHalfWidth' }
        max_count: { type: [integer, 'null'], minimum: 1, maximum: 100000, description: With `until_ci_half_width` - seeds at the most. }
        deadline_s:
          type: [number, 'null']
          exclusiveMinimum: 0
          description: The deadline of the deadline view (the probability of reaching everyone within it), s; default each point's time limit. At most the smallest time limit of the points (422 naming `deadline_s`).
        crossover_axis:
          type: [string, 'null']
          description: The axis to find the crossover along (`crossovers`); default every numeric axis with at least two values. It must be an axis of the sweep whose values are numbers, at least two, and not a layout seed (422 naming `crossover_axis`).
        tags: { $ref: '#/components/schemas/TagsOrNull' }
        note: { $ref: '#/components/schemas/NoteOrNull' }
    SweepAxis:
      type: object
      additionalProperties: false
      required: [name, values]
      properties:
        name: { $ref: '#/components/schemas/SweepAxisName' }
        values: { type: array, minItems: 1 }
    SweepSpec:
      type: object
      additionalProperties: false
      required: [base, axes, teams, seeds]
      properties:
        base: { type: object, description: 'The base request as given, with `frame_rate_hz` filled in.' }
        axes:
          type: array
          description: In grid order (by name); the last varies fastest.
          items: { $ref: '#/components/schemas/SweepAxis' }
        teams: { type: array, items: { $ref: '#/components/schemas/Team' } }
        reference: { $ref: '#/components/schemas/Team' }
        deadline_s: { type: number, exclusiveMinimum: 0 }
        crossover_axis: { type: string }
        seeds: { type: array, items: { type: integer, minimum: 0 } }
        until_ci_half_width: { type: number, exclusiveMinimum: 0 }
        max_count: { type: integer, minimum: 1 }
        until_step: { type: integer, minimum: 1 }
    SweepAccepted:
      type: object
      additionalProperties: false
      required: [id, created_at, mission_count, point_count, request, tags, note]
      properties:
        id: { type: string, format: uuid }
        created_at: { $ref: '#/components/schemas/Timestamp' }
        mission_count: { type: integer, minimum: 1 }
        point_count: { type: integer, minimum: 1 }
        request: { $ref: '#/components/schemas/SweepSpec' }
        tags: { $ref: '#/components/schemas/Tags' }
        note: { $ref: '#/components/schemas/Note' }
    SweepPreview:
      type: object
      additionalProperties: false
      required: [mission_count, point_count, request, examples]
      properties:
        mission_count: { type: integer, minimum: 1 }
        point_count: { type: integer, minimum: 1 }
        request: { $ref: '#/components/schemas/SweepSpec' }
        examples:
          type: array
          maxItems: 5
          description: The first points.
          items:
            type: object
            additionalProperties: false
            required: [index, values, scenario]
            properties:
              index: { type: integer, minimum: 0 }
              values: { type: object, description: Axis name → value. }
              scenario: { type: string }
    PointTeam:
      type: object
      additionalProperties: false
      required: [team, n, succeeded, success_rate, success_ci95, mean_s, ci95, rmst_s, rmst_ci95, within_deadline]
      properties:
        team: { $ref: '#/components/schemas/Team', description: 'The composition this team of the request is at the point (the `uavs`, `ugvs` and `ugv_controller` axes set it).' }
        n: { type: integer, minimum: 0 }
        succeeded: { type: integer, minimum: 0 }
        success_rate: { type: [number, 'null'], minimum: 0, maximum: 1 }
        success_ci95:
          description: 95 % Wilson interval of the success rate.
          oneOf: [{ $ref: '#/components/schemas/Interval' }, { type: 'null' }]
        mean_s: { type: [number, 'null'], description: Mean mission time over the successful runs only. }
        ci95:
          oneOf: [{ $ref: '#/components/schemas/Interval' }, { type: 'null' }]
        rmst_s: { type: [number, 'null'], description: Restricted mean time to full rescue, failures counted. }
        rmst_ci95:
          oneOf: [{ $ref: '#/components/schemas/Interval' }, { type: 'null' }]
        within_deadline:
          description: The probability of reaching everyone within the sweep's deadline; null without runs.
          oneOf: [{ $ref: '#/components/schemas/WithinDeadline' }, { type: 'null' }]
    WithinDeadline:
      type: object
      additionalProperties: false
      description: |
        The probability of full rescue within a deadline: 1 − S(deadline) of the
        Kaplan–Meier curve of the runs' times to full rescue (a run not done is censored at
        its time limit), with the curve's 95 % band (log(−log), Greenwood), or the Wilson
        interval of the count where that band is undefined (none or every run done).
      required: [deadline_s, n, done, probability, ci95, beyond_limits]
      properties:
        deadline_s: { type: number, exclusiveMinimum: 0 }
        n: { type: integer, minimum: 1 }
        done: { type: integer, minimum: 0, description: Runs that reached everyone by the deadline. }
        probability: { type: number, minimum: 0, maximum: 1 }
        ci95: { $ref: '#/components/schemas/Interval' }
        beyond_limits: { type: boolean, description: Some run stopped before the deadline without reaching everyone. }
    Crossing:
      type: object
      additionalProperties: false
      description: Where a curve crosses along the axis (docs/experiments.md#the-crossover).
      required: [value, ci95, direction, crossings, no_crossing_share]
      properties:
        value: { type: [number, 'null'], description: The axis value of the crossing when the estimate crosses exactly once in the range. }
        ci95:
          description: 95 % layout-bootstrap interval of that value.
          oneOf: [{ $ref: '#/components/schemas/Interval' }, { type: 'null' }]
        direction:
          description: The side of the crossing on which `first` is better (faster; likelier within the deadline).
          oneOf: [{ type: string, enum: [above, below] }, { type: 'null' }]
        crossings: { type: array, items: { type: number }, description: Every crossing of the estimate in the range, ascending. }
        no_crossing_share: { type: [number, 'null'], minimum: 0, maximum: 1, description: Share of the layout resamples with no crossing. }
    CrossoverPoint:
      type: object
      additionalProperties: false
      required: [x, pairs, layouts, ratio, ratio_ci95, second_never_done, first_within, second_within]
      properties:
        x: { type: number, description: The axis value. }
        pairs: { type: integer, minimum: 0 }
        layouts: { type: integer, minimum: 0 }
        ratio: { type: [number, 'null'], description: Paired RMST ratio `first` ÷ `second`. }
        ratio_ci95:
          oneOf: [{ $ref: '#/components/schemas/Interval' }, { type: 'null' }]
        second_never_done: { type: boolean, description: No run of `second` rescued everyone (the ratio is a bound). }
        first_within:
          oneOf: [{ $ref: '#/components/schemas/WithinDeadline' }, { type: 'null' }]
        second_within:
          oneOf: [{ $ref: '#/components/schemas/WithinDeadline' }, { type: 'null' }]
    SweepCrossover:
      type: object
      additionalProperties: false
      description: One team against its reference along one numeric axis, the other axes held at `values` (a layout-seed axis pooled).
      required: [axis, values, points_along, team, reference, first, second, points, rmst_ratio, deadline_s, deadline, warnings, sentence]
      properties:
        axis: { type: string }
        values: { type: object, description: The other axes' values held. }
        points_along: { type: array, items: { type: integer, minimum: 0 }, description: The sweep's points along the axis, in its order. }
        team: { $ref: '#/components/schemas/Team' }
        reference: { $ref: '#/components/schemas/Team' }
        first: { $ref: '#/components/schemas/Team' }
        second: { $ref: '#/components/schemas/Team' }
        points:
          type: array
          items: { $ref: '#/components/schemas/CrossoverPoint' }
        rmst_ratio: { $ref: '#/components/schemas/Crossing' }
        deadline_s: { type: number }
        deadline: { $ref: '#/components/schemas/Crossing' }
        warnings:
          type: array
          items: { $ref: '#/components/schemas/CrossoverWarning' }
        sentence: { type: string, description: The finding in words. }
    SweepPoint:
      type: object
      additionalProperties: false
      required: [index, values, scenario, counts, teams, comparisons, uav_slam_rmst, uav_sooner_a12, uav_slam_ratio, paired, warnings, verdict]
      properties:
        index: { type: integer, minimum: 0 }
        values: { type: object, description: Axis name → value. }
        scenario: { type: string }
        counts: { $ref: '#/components/schemas/StatusCounts' }
        teams:
          type: object
          description: Each team of the request by its name in the request (`request.teams`); its `team` says what it is at this point.
          additionalProperties: { $ref: '#/components/schemas/PointTeam' }
        comparisons:
          type: array
          description: Every team of the request but the reference, in the request's order, against the reference.
          items: { $ref: '#/components/schemas/TeamVsReference' }
        uav_slam_rmst:
          deprecated: true
          description: 'Deprecated: `comparisons[0].rmst`.'
          oneOf: [{ $ref: '#/components/schemas/RmstComparison' }, { type: 'null' }]
        uav_sooner_a12:
          deprecated: true
          description: 'Deprecated: `comparisons[0].first_sooner_a12`.'
          oneOf: [{ $ref: '#/components/schemas/EffectSize' }, { type: 'null' }]
        uav_slam_ratio:
          deprecated: true
          description: 'Deprecated: `comparisons[0].mission_time_ratio`.'
          oneOf: [{ $ref: '#/components/schemas/Ratio' }, { type: 'null' }]
        paired:
          description: The first comparison's.
          oneOf: [{ $ref: '#/components/schemas/Paired' }, { type: 'null' }]
        warnings:
          type: array
          description: The first comparison's.
          items: { $ref: '#/components/schemas/Warning' }
        verdict: { type: [string, 'null'], description: The first comparison's sentence (see ComparisonGroup). }
    TeamVsReference:
      type: object
      additionalProperties: false
      description: |
        One team of a sweep against its reference. `first` and `second` are the two (`team`
        and `reference` in some order): the drone team first when they are of different
        kinds, else `team` first; every ratio divides `first`'s times by `second`'s.
      required: [team, reference, first, second, rmst, first_sooner_a12, mission_time_ratio, paired, warnings, verdict]
      properties:
        team: { $ref: '#/components/schemas/Team' }
        reference: { $ref: '#/components/schemas/Team' }
        first: { $ref: '#/components/schemas/Team' }
        second: { $ref: '#/components/schemas/Team' }
        rmst:
          description: '`first` − / ÷ `second`, failures counted.'
          oneOf: [{ $ref: '#/components/schemas/RmstComparison' }, { type: 'null' }]
        first_sooner_a12:
          description: Probability that a run of `first` rescues everyone sooner than a run of `second`.
          oneOf: [{ $ref: '#/components/schemas/EffectSize' }, { type: 'null' }]
        mission_time_ratio:
          description: Mean mission times of `first` ÷ `second`, successful runs only.
          oneOf: [{ $ref: '#/components/schemas/Ratio' }, { type: 'null' }]
        paired:
          oneOf: [{ $ref: '#/components/schemas/Paired' }, { type: 'null' }]
        warnings:
          type: array
          items: { $ref: '#/components/schemas/Warning' }
        verdict: { type: [string, 'null'] }
    PooledPoints:
      type: object
      additionalProperties: false
      description: The points of a sweep that agree on every axis but a layout seed (`generator.seed`, `layouts.seed`), their runs compared as one experiment over as many layouts (paired; intervals by the bootstrap over layouts).
      required: [over, values, points, scenario, teams, comparisons]
      properties:
        over: { type: string, description: The layout-seed axis pooled over. }
        values: { type: object, description: The other axes' values. }
        points: { type: array, items: { type: integer, minimum: 0 } }
        scenario: { type: string, description: 'What the layouts are of: the points'' scenario, a generated one''s seed written `*`.' }
        teams:
          type: object
          additionalProperties: { $ref: '#/components/schemas/PointTeam' }
        comparisons:
          type: array
          items: { $ref: '#/components/schemas/TeamVsReference' }
    Sweep:
      type: object
      additionalProperties: false
      required: [id, created_at, request, tags, note, mission_count, counts, progress, done, points, pooled, crossovers, precision]
      properties:
        id: { type: string, format: uuid }
        created_at: { $ref: '#/components/schemas/Timestamp' }
        request: { $ref: '#/components/schemas/SweepSpec' }
        tags: { $ref: '#/components/schemas/Tags' }
        note: { $ref: '#/components/schemas/Note' }
        mission_count: { type: integer, minimum: 0 }
        counts: { $ref: '#/components/schemas/StatusCounts' }
        progress: { type: number, minimum: 0, maximum: 1 }
        done: { type: boolean }
        points:
          type: array
          items: { $ref: '#/components/schemas/SweepPoint' }
        pooled:
          type: array
          description: With a layout-seed axis, the points pooled over it (one entry per combination of the other axes); empty without one.
          items: { $ref: '#/components/schemas/PooledPoints' }
        crossovers:
          type: array
          description: Along each numeric axis (at least two values; not a layout seed), per combination of the other axes and per team against its reference, where the paired RMST ratio and the deadline probabilities cross; empty without such an axis.
          items: { $ref: '#/components/schemas/SweepCrossover' }
        precision:
          type: array
          items: { $ref: '#/components/schemas/Precision' }
    SweepPointDetail:
      type: object
      additionalProperties: false
      required: [index, values, groups]
      properties:
        index: { type: integer, minimum: 0 }
        values: { type: object }
        groups:
          type: array
          items: { $ref: '#/components/schemas/ComparisonGroup' }
    ReportCosts:
      type: object
      additionalProperties: false
      description: What a robot of each kind costs (default one each, so robots are the cost).
      properties:
        uav: { type: number, minimum: 0, default: 1 }
        ugv: { type: number, minimum: 0, default: 1 }
    ReportRequest:
      type: object
      additionalProperties: false
      description: |
        The site (`scenario`, `scenario_spec` or `generator`; `generator` with a `scenario`
        fills that scenario's floor, as a sweep's base does), `layouts` on it, the
        compositions and seeds, the deadline, level and costs, and any mission option as
        in `BatchRequest`. An optional field that is null is taken as absent.
      properties:
        scenario:
          anyOf: [{ $ref: '#/components/schemas/ScenarioName' }, { type: 'null' }]
        scenario_spec:
          description: The site inline (not with `scenario`); its name must not be another scenario's.
          anyOf: [{ $ref: '#/components/schemas/Scenario' }, { type: 'null' }]
        generator:
          anyOf: [{ $ref: '#/components/schemas/GeneratorRequest' }, { type: 'null' }]
        layouts:
          description: Victim layouts on the site's floor, every composition on each with the same seeds; on an imported site victims are placed on its reachable floor. Without it, the site as it is.
          anyOf: [{ $ref: '#/components/schemas/LayoutsRequest' }, { type: 'null' }]
        compositions:
          type: [array, 'null']
          minItems: 1
          uniqueItems: true
          description: 'The teams a planner can field (default `["explorer_ugv", "explorer_2ugv", "uav_ugv", "2uav_1ugv", "2uav_2ugv"]`); each must have room to start on the site.'
          items: { $ref: '#/components/schemas/Team' }
        seeds:
          type: [array, 'null']
          minItems: 1
          maxItems: 100000
          uniqueItems: true
          description: Seeds every composition runs on every layout (default `[0]`).
          items: { type: integer, minimum: 0, maximum: 18446744073709551615 }
        deadline_s: { type: [number, 'null'], exclusiveMinimum: 0, maximum: 21600, description: 'The deadline, s (default the time limit; at most the time limit).' }
        level: { type: [number, 'null'], exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.9, description: The probability within the deadline a composition must reach. }
        costs:
          anyOf: [{ $ref: '#/components/schemas/ReportCosts' }, { type: 'null' }]
        detector:
          anyOf: [{ $ref: '#/components/schemas/Detector' }, { type: 'null' }]
        ugv_start:
          anyOf: [{ $ref: '#/components/schemas/UgvStart' }, { type: 'null' }]
        noise: { type: [boolean, 'null'] }
        field_noise:
          anyOf: [{ $ref: '#/components/schemas/FieldNoise' }, { type: 'null' }]
        sensor_noise:
          anyOf: [{ $ref: '#/components/schemas/SensorNoise' }, { type: 'null' }]
        time_limit_s: { type: [number, 'null'], exclusiveMinimum: 0, maximum: 21600 }
        frame_rate_hz: { type: [number, 'null'], minimum: 0, maximum: 125, description: '0 records none.' }
        radio:
          anyOf: [{ $ref: '#/components/schemas/RadioOptions' }, { type: 'null' }]
        ugv_planner:
          anyOf: [{ $ref: '#/components/schemas/UgvPlanner' }, { type: 'null' }]
        spotting:
          anyOf: [{ $ref: '#/components/schemas/Spotting' }, { type: 'null' }]
        visit_order:
          anyOf: [{ $ref: '#/components/schemas/VisitOrder' }, { type: 'null' }]
        approach_limit_m:
          $ref: '#/components/schemas/ApproachLimit'
        avoid_timeout_s:
          $ref: '#/components/schemas/AvoidTimeout'
        share_sightings: { type: [boolean, 'null'], default: true }
        explorer:
          anyOf: [{ $ref: '#/components/schemas/ExplorerOptions' }, { type: 'null' }]
        endurance:
          anyOf: [{ $ref: '#/components/schemas/Endurance' }, { type: 'null' }]
        uav_flight:
          anyOf: [{ $ref: '#/components/schemas/UavFlight' }, { type: 'null' }]
        tags: { $ref: '#/components/schemas/TagsOrNull' }
        note: { $ref: '#/components/schemas/NoteOrNull' }
    ReportSite:
      type: object
      additionalProperties: false
      required: [name, arena_m, victims, layouts]
      properties:
        name: { type: string, description: The site's scenario name (the base of its layouts). }
        arena_m:
          type: array
          minItems: 2
          maxItems: 2
          items: { type: number, minimum: 0 }
          description: The arena's size [x, y], m.
        victims:
          type: array
          minItems: 2
          maxItems: 2
          items: { type: integer, minimum: 0 }
          description: Victims per layout, [fewest, most].
        layouts: { type: integer, minimum: 0, description: 'Layouts run (0: the scenario as it is).' }
    ReportSpec:
      type: object
      additionalProperties: false
      required: [base, compositions, seeds, deadline_s, level, costs, site]
      properties:
        base: { type: object, description: 'The site and mission options as given (`scenario` the inline site''s name; `frame_rate_hz` filled in).' }
        compositions: { type: array, minItems: 1, items: { $ref: '#/components/schemas/Team' } }
        seeds: { type: array, minItems: 1, items: { type: integer, minimum: 0 } }
        deadline_s: { type: number, exclusiveMinimum: 0 }
        level: { type: number, exclusiveMinimum: 0, exclusiveMaximum: 1 }
        costs:
          type: object
          additionalProperties: false
          required: [uav, ugv]
          properties:
            uav: { type: number, minimum: 0 }
            ugv: { type: number, minimum: 0 }
        scenario_spec: { $ref: '#/components/schemas/Scenario' }
        site: { $ref: '#/components/schemas/ReportSite' }
    ReportAccepted:
      type: object
      additionalProperties: false
      required: [id, created_at, mission_count, request, tags, note]
      properties:
        id: { type: string, format: uuid }
        created_at: { $ref: '#/components/schemas/Timestamp' }
        mission_count: { type: integer, minimum: 1 }
        request: { $ref: '#/components/schemas/ReportSpec' }
        tags: { $ref: '#/components/schemas/Tags' }
        note: { $ref: '#/components/schemas/Note' }
    ReportPreview:
      type: object
      additionalProperties: false
      required: [mission_count, request, site]
      properties:
        mission_count: { type: integer, minimum: 1 }
        request: { $ref: '#/components/schemas/ReportSpec' }
        site: { $ref: '#/components/schemas/ReportSite' }
    Within:
      type: object
      additionalProperties: false
      required: [deadline_s, n, done, probability, ci95, beyond_limits]
      description: The Kaplan–Meier probability of reaching everyone within the deadline, with its 95 % interval (the curve's log(−log) band; Wilson's where the band is undefined, at 0 and 1).
      properties:
        deadline_s: { type: number, exclusiveMinimum: 0 }
        n: { type: integer, minimum: 1 }
        done: { type: integer, minimum: 0, description: Runs that reached everyone by the deadline. }
        probability: { type: number, minimum: 0, maximum: 1 }
        ci95: { $ref: '#/components/schemas/Interval' }
        beyond_limits: { type: boolean, description: Some run stopped (its time limit) before the deadline without reaching everyone. }
    ReportRow:
      type: object
      additionalProperties: false
      required: [team, uavs, ugvs, cost, n, succeeded, rmst_s, rmst_ci95, within_deadline, meets_level]
      properties:
        team: { $ref: '#/components/schemas/Team' }
        uavs: { type: integer, minimum: 0, maximum: 4 }
        ugvs: { type: integer, minimum: 1, maximum: 4 }
        cost: { type: number, minimum: 0 }
        n: { type: integer, minimum: 0, description: Finished runs (cancelled excluded). }
        succeeded: { type: integer, minimum: 0 }
        rmst_s: { type: [number, 'null'], description: Restricted mean time to full rescue up to the time limit, failures counted, s. }
        rmst_ci95:
          oneOf: [{ $ref: '#/components/schemas/Interval' }, { type: 'null' }]
        within_deadline:
          oneOf: [{ $ref: '#/components/schemas/Within' }, { type: 'null' }]
        meets_level: { type: boolean, description: The probability's point estimate is at least the level. }
    ReportWarning:
      type: object
      additionalProperties: false
      required: [code, message]
      properties:
        code:
          type: string
          enum: [few_layouts, censored_at_limit, runs_unfinished, runs_missing]
          description: |
            `few_layouts`: fewer than 10 victim layouts. `censored_at_limit`: some runs of a composition did not reach everyone by the time limit (counted as not done; the RMST a bound).
            `runs_unfinished`: missions still queued or running (the table is partial). `runs_missing`: missions failed or cancelled (retry them).
        message: { type: string }
    ReportCurve:
      type: object
      additionalProperties: false
      required: [team, curve]
      properties:
        team: { $ref: '#/components/schemas/Team' }
        curve:
          type: array
          description: Fraction of runs with everyone reached by t (Kaplan–Meier over runs).
          items: { $ref: '#/components/schemas/CurvePoint' }
    Report:
      type: object
      additionalProperties: false
      required: [id, created_at, request, tags, note, mission_count, counts, progress, done, site, deadline_s, level, table, cheapest, verdict, curves, warnings]
      properties:
        id: { type: string, format: uuid }
        created_at: { $ref: '#/components/schemas/Timestamp' }
        request: { $ref: '#/components/schemas/ReportSpec' }
        tags: { $ref: '#/components/schemas/Tags' }
        note: { $ref: '#/components/schemas/Note' }
        mission_count: { type: integer, minimum: 0 }
        counts: { $ref: '#/components/schemas/StatusCounts' }
        progress: { type: number, minimum: 0, maximum: 1 }
        done: { type: boolean }
        site: { $ref: '#/components/schemas/ReportSite' }
        deadline_s: { type: number, exclusiveMinimum: 0 }
        level: { type: number, exclusiveMinimum: 0, exclusiveMaximum: 1 }
        table:
          type: array
          description: Ranked by the probability within the deadline (descending; rows without runs last), then RMST (ascending), then cost, then name.
          items: { $ref: '#/components/schemas/ReportRow' }
        cheapest:
          description: The cheapest composition whose probability is at least the level (ties by probability, then RMST); null when none is.
          oneOf: [{ $ref: '#/components/schemas/Team' }, { type: 'null' }]
        verdict: { type: string, description: One sentence led by the numbers (partial runs and no composition meeting the level said plainly). }
        curves:
          type: array
          items: { $ref: '#/components/schemas/ReportCurve' }
        warnings:
          type: array
          items: { $ref: '#/components/schemas/ReportWarning' }
    Interval:
      type: array
      items: { type: number }
      minItems: 2
      maxItems: 2
      description: '[low, high], 95 %.'
    TeamSummary:
      type: object
      additionalProperties: false
      description: |
        `n` counts finished runs (cancelled excluded). `rmst_s` and the curves count every
        run, one that did not rescue everyone as not done by its time limit (censored there,
        whatever its outcome); `mean_s`,
        `median_s`, `std_s` and `ci95` are over the successful runs only (only they have a
        mission time); 95 % Student-t CI of the mean.
      required: [team, n, succeeded, success_rate, mean_s, median_s, std_s, ci95, mean_search_s, mean_rescue_s, mean_controller_done_s, controller_done_ci95, rmst_s, rmst_ci95, victims_curve, runs_curve]
      properties:
        team: { $ref: '#/components/schemas/Team', description: "The team's own name (the study's team of its kind when the group has no run of that side)." }
        n: { type: integer, minimum: 0 }
        succeeded: { type: integer, minimum: 0 }
        success_rate: { type: [number, 'null'], minimum: 0, maximum: 1 }
        mean_s: { type: [number, 'null'] }
        median_s: { type: [number, 'null'] }
        std_s: { type: [number, 'null'] }
        ci95:
          oneOf:
            - { $ref: '#/components/schemas/Interval' }
            - { type: 'null' }
        mean_search_s: { type: [number, 'null'] }
        mean_rescue_s: { type: [number, 'null'] }
        mean_controller_done_s:
          type: [number, 'null']
          description: Mean `controller_done_s` (the study's own end point) over the runs that have one.
        controller_done_ci95:
          oneOf:
            - { $ref: '#/components/schemas/Interval' }
            - { type: 'null' }
        rmst_s:
          type: [number, 'null']
          description: Restricted mean time to full rescue up to the time limit, s, over every run (Kaplan–Meier, a run that did not rescue everyone censored at its time limit); null without runs.
        rmst_ci95:
          oneOf:
            - { $ref: '#/components/schemas/Interval' }
            - { type: 'null' }
        victims_curve:
          type: array
          description: Fraction of victims reached by time t (Kaplan–Meier over victims; at most 500 points).
          items: { $ref: '#/components/schemas/CurvePoint' }
        runs_curve:
          type: array
          description: Fraction of runs with every victim reached by time t (Kaplan–Meier over runs; at most 500 points).
          items: { $ref: '#/components/schemas/CurvePoint' }
    CurvePoint:
      type: object
      additionalProperties: false
      required: [t, fraction, ci95]
      properties:
        t: { type: number, minimum: 0 }
        fraction: { type: number, minimum: 0, maximum: 1 }
        ci95:
          description: 95 % band (log(−log) transform, Greenwood); null once every unit is done.
          oneOf:
            - { $ref: '#/components/schemas/Interval' }
            - { type: 'null' }
    RmstComparison:
      type: object
      additionalProperties: false
      description: The drone team's RMST against the SLAM team's (independent samples).
      required: [difference, difference_ci95, ratio, ratio_ci95]
      properties:
        difference: { type: number, description: 'uav_ugv − slam_ugv, s (< 0: the drone team is done sooner).' }
        difference_ci95: { $ref: '#/components/schemas/Interval' }
        ratio: { type: number, exclusiveMinimum: 0, description: 'uav_ugv / slam_ugv.' }
        ratio_ci95: { $ref: '#/components/schemas/Interval' }
    EffectSize:
      type: object
      additionalProperties: false
      description: Vargha–Delaney A12 of the time to full rescue, failed runs ranked last.
      required: [a12, ci95]
      properties:
        a12: { type: number, minimum: 0, maximum: 1, description: 'Probability that a uav_ugv run rescues everyone sooner than a slam_ugv run (0.5: no difference).' }
        ci95:
          description: DeLong 95 % interval; null with fewer than two runs a team.
          oneOf:
            - { $ref: '#/components/schemas/Interval' }
            - { type: 'null' }
    Protocol:
      type: object
      additionalProperties: false
      description: |
        Every option that changes what a team does. Both teams read the shared fields; only
        the drone team reads `drone`'s, only the ground team `ground`'s (null when the
        group has no run of that team). `uav_ugv` and `slam_ugv` are deprecated copies of
        `drone` and `ground`.
      required: [name, noise, field_noise, sensor_noise, time_limit_s, ugv_planner, visit_order, avoid_timeout_s, drone, ground, uav_ugv, slam_ugv]
      properties:
        name: { type: string, description: '`reference`, or the improvements on, joined by `+`.' }
        noise: { type: boolean }
        field_noise:
          $ref: '#/components/schemas/FieldNoise'
          description: The field noise that acted (all off without `noise`, whatever was asked).
        sensor_noise:
          $ref: '#/components/schemas/SensorNoise'
          description: The sensor-noise sources that acted (all off without `noise`, whatever was asked).
        time_limit_s: { type: number }
        ugv_planner: { $ref: '#/components/schemas/UgvPlanner' }
        visit_order: { $ref: '#/components/schemas/VisitOrder' }
        avoid_timeout_s: { $ref: '#/components/schemas/AvoidTimeout' }
        drone:
          oneOf:
            - type: object
              additionalProperties: false
              required: [team, detector, ugv_start, radio, endurance, uav_flight]
              properties:
                team: { $ref: '#/components/schemas/Team' }
                detector: { $ref: '#/components/schemas/Detector' }
                ugv_start: { $ref: '#/components/schemas/UgvStart' }
                radio: { $ref: '#/components/schemas/RadioOptions' }
                endurance: { $ref: '#/components/schemas/Endurance' }
                uav_flight: { $ref: '#/components/schemas/UavFlight' }
                explorer:
                  $ref: '#/components/schemas/ExplorerOptions'
                  description: A drone team's explorers' own options (`uav_explorer_ugv`, …; absent for drone-guided teams); such teams with different ones are not pooled.
            - { type: 'null' }
        ground:
          oneOf:
            - type: object
              additionalProperties: false
              required: [team, share_sightings, spotting, approach_limit_m]
              properties:
                team: { $ref: '#/components/schemas/Team' }
                explorer:
                  $ref: '#/components/schemas/ExplorerOptions'
                  description: An explorer team's own options (absent for SLAM teams); explorers with different ones are not pooled.
                share_sightings: { type: boolean }
                spotting: { $ref: '#/components/schemas/Spotting' }
                approach_limit_m: { $ref: '#/components/schemas/ApproachLimit' }
            - { type: 'null' }
        uav_ugv:
          deprecated: true
          description: 'Deprecated: `drone`.'
          oneOf:
            - type: object
              additionalProperties: false
              required: [team, detector, ugv_start, radio, endurance, uav_flight]
              properties:
                team: { $ref: '#/components/schemas/Team' }
                detector: { $ref: '#/components/schemas/Detector' }
                ugv_start: { $ref: '#/components/schemas/UgvStart' }
                radio: { $ref: '#/components/schemas/RadioOptions' }
                endurance: { $ref: '#/components/schemas/Endurance' }
                uav_flight: { $ref: '#/components/schemas/UavFlight' }
                explorer:
                  $ref: '#/components/schemas/ExplorerOptions'
                  description: A drone team's explorers' own options (`uav_explorer_ugv`, …; absent for drone-guided teams); such teams with different ones are not pooled.
            - { type: 'null' }
        slam_ugv:
          deprecated: true
          description: 'Deprecated: `ground`.'
          oneOf:
            - type: object
              additionalProperties: false
              required: [team, share_sightings, spotting, approach_limit_m]
              properties:
                team: { $ref: '#/components/schemas/Team' }
                explorer:
                  $ref: '#/components/schemas/ExplorerOptions'
                  description: An explorer team's own options (absent for SLAM teams); explorers with different ones are not pooled.
                share_sightings: { type: boolean }
                spotting: { $ref: '#/components/schemas/Spotting' }
                approach_limit_m: { $ref: '#/components/schemas/ApproachLimit' }
            - { type: 'null' }
    Ratio:
      type: object
      additionalProperties: false
      description: mean uav_ugv mission time / mean slam_ugv mission time, 95 % CI by the log-scale delta method.
      required: [ratio, ci95]
      properties:
        ratio: { type: number, exclusiveMinimum: 0 }
        ci95:
          oneOf:
            - { $ref: '#/components/schemas/Interval' }
            - { type: 'null' }
    ComparisonGroup:
      type: object
      additionalProperties: false
      description: One scenario content, one simulation code (sim-core version and build), one protocol (results of different versions, builds, contents or protocols are never pooled).
      required: [scenario, scenario_hash, version, sim_build, detector, protocol, teams, drone_vs_ground_ratio, drone_vs_ground_rmst, drone_sooner_a12, uav_slam_ratio, uav_slam_rmst, uav_sooner_a12, paired, warnings, verdict, layouts]
      properties:
        scenario: { type: string }
        scenario_hash: { type: string, description: SHA-256 of the scenario's JSON; empty for results stored before it was recorded. }
        version: { type: string, description: The sim-core version of the runs. }
        sim_build: { type: string, description: "The build of the simulation code of the runs (`MissionResult.sim_build`)." }
        detector: { $ref: '#/components/schemas/Detector' }
        protocol: { $ref: '#/components/schemas/Protocol' }
        teams:
          type: object
          additionalProperties: false
          required: [drone, ground, uav_ugv, slam_ugv]
          properties:
            drone: { $ref: '#/components/schemas/TeamSummary' }
            ground: { $ref: '#/components/schemas/TeamSummary' }
            uav_ugv: { $ref: '#/components/schemas/TeamSummary', deprecated: true, description: 'Deprecated: `drone`.' }
            slam_ugv: { $ref: '#/components/schemas/TeamSummary', deprecated: true, description: 'Deprecated: `ground` (whatever its robots run).' }
        drone_vs_ground_ratio:
          description: Mean mission time of the drone team ÷ the ground team's, over the successful runs only.
          oneOf:
            - { $ref: '#/components/schemas/Ratio' }
            - { type: 'null' }
        drone_vs_ground_rmst:
          description: The drone team's restricted mean time to full rescue − / ÷ the ground team's, failures counted.
          oneOf:
            - { $ref: '#/components/schemas/RmstComparison' }
            - { type: 'null' }
        drone_sooner_a12:
          description: Probability that a drone-team run rescues everyone sooner than a ground-team run.
          oneOf:
            - { $ref: '#/components/schemas/EffectSize' }
            - { type: 'null' }
        uav_slam_ratio:
          deprecated: true
          description: 'Deprecated: `drone_vs_ground_ratio`.'
          oneOf:
            - { $ref: '#/components/schemas/Ratio' }
            - { type: 'null' }
        uav_slam_rmst:
          deprecated: true
          description: 'Deprecated: `drone_vs_ground_rmst`.'
          oneOf:
            - { $ref: '#/components/schemas/RmstComparison' }
            - { type: 'null' }
        uav_sooner_a12:
          deprecated: true
          description: 'Deprecated: `drone_sooner_a12`.'
          oneOf:
            - { $ref: '#/components/schemas/EffectSize' }
            - { type: 'null' }
        paired:
          description: The teams on the same layouts with the same seeds; null when the group holds no such pair.
          oneOf:
            - { $ref: '#/components/schemas/Paired' }
            - { type: 'null' }
        warnings:
          type: array
          items: { $ref: '#/components/schemas/Warning' }
        layouts:
          type: [integer, 'null']
          minimum: 1
          description: Layouts of the scenario's floor pooled in this group (its runs are on generated layouts of one family, which `scenario_hash` then names, `L` and 8 hex digits); null for a scenario as it is.
        verdict:
          type: [string, 'null']
          description: One sentence a planner can read, built from the numbers (the paired comparison when there is one; a bound, not a ratio, when the ground team never rescued everyone); null unless both teams have runs.
    Paired:
      type: object
      additionalProperties: false
      description: |
        Pairs are a drone-team run and a ground-team run on the same layout (scenario content)
        with the same seed. Per pair, a run that rescued everyone beats one that did not; between
        two that did, the sooner wins; two that did not tie. Times are restricted to `tau_s` (the
        shortest time limit of the pairs' runs; a run that did not rescue everyone counts as
        `tau_s`), so every run's restricted time is observed. Intervals are a cluster bootstrap
        over layouts (2,000 resamples from a fixed seed; percentile), null with one layout.
      required: [pairs, layouts, drone_first, ground_first, ties, drone_win_rate, drone_win_rate_ci95, tau_s, drone_mean_s, ground_mean_s, difference_s, difference_ci95, ratio, ratio_ci95, layout_ratios, ground_never_done, drone_never_done]
      properties:
        pairs: { type: integer, minimum: 1 }
        layouts: { type: integer, minimum: 1 }
        drone_first: { type: integer, minimum: 0 }
        ground_first: { type: integer, minimum: 0 }
        ties: { type: integer, minimum: 0, description: Equal times, or neither rescued everyone. }
        drone_win_rate: { type: number, minimum: 0, maximum: 1, description: '`drone_first / pairs` (a tie is not a win).' }
        drone_win_rate_ci95: { $ref: '#/components/schemas/Interval' }
        tau_s: { type: number, minimum: 0 }
        drone_mean_s: { type: number, minimum: 0, description: Mean restricted time to full rescue of the drone team over the pairs. }
        ground_mean_s: { type: number, minimum: 0 }
        difference_s: { type: number, description: Mean over pairs of drone − ground restricted time (< 0 the drone team sooner). }
        difference_ci95:
          oneOf:
            - { $ref: '#/components/schemas/Interval' }
            - { type: 'null' }
        ratio: { type: [number, 'null'], minimum: 0, description: '`drone_mean_s / ground_mean_s`; an upper bound when `ground_never_done`.' }
        ratio_ci95:
          oneOf:
            - { $ref: '#/components/schemas/Interval' }
            - { type: 'null' }
        layout_ratios:
          description: Each layout's ratio of mean restricted times, as a distribution; null when no layout has a ground mean above 0.
          oneOf:
            - type: object
              additionalProperties: false
              required: [q1, median, q3]
              properties:
                q1: { type: number }
                median: { type: number }
                q3: { type: number }
            - { type: 'null' }
        ground_never_done: { type: boolean, description: No ground run of any pair rescued everyone. }
        drone_never_done: { type: boolean }
    CrossoverWarning:
      type: object
      additionalProperties: false
      required: [code, message]
      properties:
        code:
          type: string
          enum: [no_crossover, several_crossovers, crossover_uncertain, points_without_ratio, ratio_is_a_bound]
          description: |
            `no_crossover`: the ratio stays on one side of 1 over the range (or fewer than two points have one).
            `several_crossovers`: it crosses more than once; each crossing is listed and none chosen.
            `crossover_uncertain`: both points beside the crossing have ratio intervals that include 1.
            `points_without_ratio`: some axis values have no pairs yet. `ratio_is_a_bound`: at some values the second side never rescued everyone.
        message: { type: string }
    Warning:
      type: object
      additionalProperties: false
      required: [code, message]
      properties:
        code:
          type: string
          enum: [no_variation, censored_at_limit, few_pairs, few_runs, mixed_versions, scan_path_blocked]
          description: |
            `no_variation`: a team rescued everyone in every run at the same time (noise off, one layout): zero-width intervals.
            `censored_at_limit`: a team never rescued everyone within the limit: its RMST is the limit and a ratio with it a bound.
            `few_pairs`: fewer than 10 pairs. `few_runs`: an unpaired team with fewer than 5 runs.
            `mixed_versions`: runs of different simulation builds.
            `scan_path_blocked`: on an imported site, the walls block legs of the SLAM robot's fixed scan path (the faithful robot cannot follow it and fails as it would).
        message: { type: string }
    Comparisons:
      type: object
      additionalProperties: false
      required: [groups]
      properties:
        groups:
          type: array
          items: { $ref: '#/components/schemas/ComparisonGroup' }
    ScenarioBrief:
      type: object
      additionalProperties: false
      required: [name, description, builtin, victims, obstacles, arena_size]
      properties:
        name: { type: string }
        description: { type: string }
        builtin: { type: boolean }
        victims: { type: integer, minimum: 0 }
        obstacles: { type: integer, minimum: 0 }
        arena_size: { $ref: '#/components/schemas/Vec2' }
    ImportedSite:
      type: object
      additionalProperties: false
      required: [name, format, skipped, scenario]
      properties:
        name: { type: string, description: The stored scenario's name. }
        format: { type: string, enum: [ros_map, webots, movingai] }
        skipped:
          type: array
          items: { type: string }
          description: What the file held that was not imported, named (`Table (×6)`, `Sphere in Solid lamp`).
        scenario: { $ref: '#/components/schemas/ScenarioBrief' }
    ScenarioList:
      type: object
      additionalProperties: false
      required: [scenarios]
      properties:
        scenarios:
          type: array
          items: { $ref: '#/components/schemas/ScenarioBrief' }
    Scenario:
      type: object
      additionalProperties: false
      description: |
        A scenario (SPEC §6). Validated on submission: errors name the field (e.g.
        `victims[1].position`). Beyond the limits stated here, the server refuses (422) what
        a schema cannot say: start poses, waypoints, obstacle centres and victims off the
        arena floor (the rectangle `arena.center` ± `arena.size` / 2, edges included); a
        victim or the UGV start inside an obstacle; more than 50,000 obstacles and victims
        together, or more than 1,000 victims; duplicate victim ids; a rotation axis of length ≤ 1e-9; a name, id or
        victim id that is blank after trimming.
      required: [name, arena, uav_start, ugv_start, victims]
      properties:
        name:
          type: string
          pattern: '^[A-Za-z0-9._-]{1,64}$'
          description: 1–64 of `[A-Za-z0-9._-]`, usable in URLs and CSV.
        description: { type: string, maxLength: 10000 }
        arena:
          type: object
          additionalProperties: false
          required: [center, size, wall_height, wall_thickness]
          properties:
            center: { $ref: '#/components/schemas/Vec2' }
            size:
              type: array
              items: { type: number, exclusiveMinimum: 0, maximum: 200 }
              minItems: 2
              maxItems: 2
              description: Floor size (x, y), m.
            wall_height: { $ref: '#/components/schemas/ObjectSize' }
            wall_thickness: { $ref: '#/components/schemas/ObjectSize' }
        uav_start:
          type: object
          additionalProperties: false
          required: [position]
          properties:
            position:
              allOf: [{ $ref: '#/components/schemas/Vec3' }]
              description: On the floor, z in [0, 100] m.
            yaw: { type: number }
        ugv_start:
          type: object
          additionalProperties: false
          required: [position]
          properties:
            position: { $ref: '#/components/schemas/Vec2' }
            yaw: { type: number }
        uav_starts:
          type: array
          maxItems: 3
          description: Start poses of UAVs 1, 2, … of a team of several (UAV 0 starts at `uav_start`); further robots are placed beside the first (docs/team-size.md).
          items:
            type: object
            additionalProperties: false
            required: [position]
            properties:
              position: { $ref: '#/components/schemas/Vec3' }
              yaw: { type: number }
        ugv_starts:
          type: array
          maxItems: 3
          description: Start poses of UGVs 1, 2, … (UGV 0 starts at `ugv_start`); not inside an obstacle.
          items:
            type: object
            additionalProperties: false
            required: [position]
            properties:
              position: { $ref: '#/components/schemas/Vec2' }
              yaw: { type: number }
        uav_waypoints:
          type: [array, 'null']
          minItems: 1
          maxItems: 10000
          items: { $ref: '#/components/schemas/Vec3' }
          description: Over the floor, altitude in (0, 100] m; omit it (or null) to have one generated.
        ugv_scan_waypoints:
          type: [array, 'null']
          minItems: 1
          maxItems: 10000
          items: { $ref: '#/components/schemas/Vec2' }
          description: On the floor; omit it (or null) to have one generated.
        obstacles:
          type: array
          maxItems: 50000
          items:
            oneOf:
              - type: object
                additionalProperties: false
                required: [kind, position, scale]
                properties:
                  kind: { const: rock }
                  position: { $ref: '#/components/schemas/Vec3' }
                  scale: { type: number, minimum: 0.01, maximum: 100, description: 'Uniform scale of the reference rock mesh (0.133 × 0.111 × 0.105 m at 1): 0.01 to 100.' }
                  yaw: { type: number }
              - type: object
                additionalProperties: false
                required: [kind, position, size]
                properties:
                  kind: { const: box }
                  position: { $ref: '#/components/schemas/Vec3' }
                  size:
                    type: array
                    items: { $ref: '#/components/schemas/ObjectSize' }
                    minItems: 3
                    maxItems: 3
                  name: { type: [string, 'null'], maxLength: 100 }
                  yaw: { type: number }
        victims:
          type: array
          maxItems: 1000
          items:
            type: object
            additionalProperties: false
            required: [id, posture, position, rotation, scale, shirt_color]
            properties:
              id: { type: string, minLength: 1, maxLength: 100, pattern: '\S' }
              posture: { type: string, enum: [face_up, sitting] }
              position: { $ref: '#/components/schemas/Vec3' }
              rotation:
                type: object
                additionalProperties: false
                required: [axis, angle]
                properties:
                  axis: { $ref: '#/components/schemas/Vec3' }
                  angle: { type: number }
              scale: { $ref: '#/components/schemas/ObjectSize' }
              shirt_color:
                type: array
                items: { type: number, minimum: 0, maximum: 1 }
                minItems: 3
                maxItems: 3
                description: RGB, each channel in [0, 1].
    ObjectSize:
      type: number
      exclusiveMinimum: 0
      maximum: 100
      description: A size or scale, > 0 and at most 100.
    MissionOptions:
      type: object
      required: [team, detector, ugv_start, seed, noise, time_limit_s, frame_rate_hz, radio]
      properties:
        team: { $ref: '#/components/schemas/Team' }
        detector: { $ref: '#/components/schemas/Detector' }
        ugv_start: { $ref: '#/components/schemas/UgvStart' }
        seed: { type: integer, minimum: 0 }
        noise: { type: boolean }
        time_limit_s: { type: number }
        frame_rate_hz: { type: number }
        radio: { $ref: '#/components/schemas/RadioOptionsFull' }
        ugv_planner: { $ref: '#/components/schemas/UgvPlanner' }
        spotting: { $ref: '#/components/schemas/Spotting' }
        visit_order: { $ref: '#/components/schemas/VisitOrder' }
        approach_limit_m: { $ref: '#/components/schemas/ApproachLimit' }
        avoid_timeout_s: { $ref: '#/components/schemas/AvoidTimeout' }
        share_sightings: { type: boolean }
        field_noise: { $ref: '#/components/schemas/FieldNoise' }
        sensor_noise: { $ref: '#/components/schemas/SensorNoise' }
        explorer: { $ref: '#/components/schemas/ExplorerOptions' }
        endurance: { $ref: '#/components/schemas/Endurance' }
        uav_flight: { $ref: '#/components/schemas/UavFlight' }
    SensorNoise:
      type: object
      additionalProperties: false
      description: |
        Which sensor-noise sources act with `noise` on (a member left out of a request is on;
        answers give all four): `ir`, the IR sensors' lookup-table noise (the study's Webots
        model, its only noise); `gps`, σ 0.01 m per axis on a UAV and 0.005 m on a ground
        robot; `compass`, σ 0.005 rad on a ground robot's heading; `imu`, a UAV's inertial
        unit (σ 0.002 rad per angle) and gyro (0.005 rad/s). The study's GPS, compass and
        inertial sensors are Webots' ideal defaults; these magnitudes are ours. A source
        switched off still draws its numbers, so the others read what they read with it on.
        Results stored before this field ran with all four.
      properties:
        ir: { type: boolean }
        gps: { type: boolean }
        compass: { type: boolean }
        imu: { type: boolean }
    FieldNoise:
      type: object
      additionalProperties: false
      description: |
        Field noise beyond the sensors', each acting only with `noise` on (a member left out
        of a request is on; answers give all three): `tracks`, each
        track's speed × (1 + an Ornstein–Uhlenbeck error, σ 5 %, correlation time 2 s);
        `gusts`, a horizontal force on each UAV (σ 0.05 N per axis, 2 s); `camera`, pixel
        noise on every camera (each RGB channel + a Gaussian of σ 0.007 of full scale,
        clamped at 3σ, new every frame). Results stored before a source existed ran
        without it, and say so (`false`).
      properties:
        tracks: { type: boolean }
        gusts: { type: boolean }
        camera: { type: boolean }
    VictimSummary:
      type: object
      required: [id, position, detected_by, detected_at_s, reported_position, report_error_m, reached_at_s]
      properties:
        id: { type: string }
        position: { $ref: '#/components/schemas/Vec2' }
        detected_by: { type: [string, 'null'], description: '`uav`, `ugv` or null.' }
        detected_at_s: { type: [number, 'null'] }
        reported_position:
          oneOf:
            - { $ref: '#/components/schemas/Vec2' }
            - { type: 'null' }
        report_error_m: { type: [number, 'null'], description: Against the victim the camera actually saw. }
        reached_at_s: { type: [number, 'null'], description: 'Within 0.25 m after the team detected it.' }
        passed_undetected_at_s: { type: [number, 'null'], description: 'First drive-by within 0.25 m before anyone detected it (counts for nothing).' }
        sightings: { type: integer, minimum: 0, description: Detections attributed to it. }
        reached_by: { type: string, description: 'The ground robot that reached it (teams of several robots).' }
        visits: { type: integer, minimum: 1, description: 'Drone-guided arrivals at it (teams of several robots; more than one is a duplicate visit).' }
    RobotSummary:
      type: object
      additionalProperties: false
      required: [robot, path_m, collisions, victims, busy_s, idle_s]
      properties:
        robot: { type: string, description: '`uav`, `uav1`, … `ugv`, `ugv1`, … (robot 0 of a kind has the bare name).' }
        path_m: { type: number, minimum: 0 }
        collisions: { type: integer, minimum: 0 }
        victims: { type: integer, minimum: 0, description: 'UGVs: victims it reached first; UAVs: victims it reported first.' }
        busy_s: { type: number, minimum: 0 }
        idle_s: { type: number, minimum: 0 }
        battery: { $ref: '#/components/schemas/BatterySummary' }
    FleetSummary:
      type: object
      additionalProperties: false
      required: [robots, robot_seconds, duplicate_visits, robot_contacts, peer_radio]
      properties:
        robots: { type: array, items: { $ref: '#/components/schemas/RobotSummary' } }
        robot_seconds: { type: number, minimum: 0, description: 'Robots × the time the mission took (to full rescue, else until it stopped).' }
        duplicate_visits: { type: integer, minimum: 0 }
        robot_contacts: { type: integer, minimum: 0, description: Collision starts between two UGVs. }
        peer_radio: { $ref: '#/components/schemas/RadioStats' }
    RadioStats:
      type: object
      required: [sent, received, rejected, dropped]
      properties:
        sent: { type: integer, minimum: 0 }
        received: { type: integer, minimum: 0 }
        rejected: { type: integer, minimum: 0 }
        dropped: { type: integer, minimum: 0 }
    MissionResult:
      type: object
      description: What a finished mission records (SPEC §7), as the CLI prints with `--json`.
      required: [outcome, mission_time_s, search_time_s, rescue_time_s, sim_time_s, wall_time_s, real_time_factor, steps, victims, uav_path_m, ugv_path_m, ugv_collisions, radio, scenario, team, detector, seed, version, options]
      properties:
        outcome: { $ref: '#/components/schemas/Outcome' }
        mission_time_s: { type: [number, 'null'] }
        search_time_s: { type: [number, 'null'] }
        rescue_time_s: { type: [number, 'null'] }
        controller_done_s:
          type: [number, 'null']
          description: |
            The study's own end point: when the UGV's controller believed it was finished
            (uav_ugv: arrival at the last received coordinate; slam_ugv: its last revisit).
        sim_time_s: { type: number, minimum: 0 }
        wall_time_s: { type: number, minimum: 0 }
        real_time_factor: { type: [number, 'null'], description: null only when the wall time was 0. }
        steps: { type: integer, minimum: 0 }
        victims:
          type: array
          items: { $ref: '#/components/schemas/VictimSummary' }
        uav_path_m: { type: number, minimum: 0 }
        ugv_path_m: { type: number, minimum: 0 }
        ugv_collisions: { type: integer, minimum: 0 }
        false_detections: { type: integer, minimum: 0, description: Detections attributed to no victim. }
        radio: { $ref: '#/components/schemas/RadioStats' }
        fleet: { $ref: '#/components/schemas/FleetSummary' }
        scenario: { type: string }
        team: { $ref: '#/components/schemas/Team' }
        detector: { $ref: '#/components/schemas/Detector' }
        seed: { type: integer, minimum: 0 }
        version: { type: string, description: The sim-core version that ran it (the crate version, which does not change with the simulation code). }
        sim_build:
          type: string
          description: |
            The build of the simulation code that ran it: the first 16 hex digits of the
            SHA-256 of sim-core's sources, manifest and data files when the server was
            built. Filled in by the server when it stores a result (a result of another
            build is never compared in one group with it); empty for results stored before
            it was recorded. Absent from `sar run --json`, which prints sim-core's result.
        scenario_hash:
          type: string
          description: SHA-256 (hex) of the scenario's JSON it ran on; empty for results stored before it was recorded.
        options: { $ref: '#/components/schemas/MissionOptions' }
    UavFrame:
      type: object
      required: [position, rpy, waypoint, state, footprint_half]
      properties:
        position: { $ref: '#/components/schemas/Vec3' }
        rpy: { $ref: '#/components/schemas/Vec3' }
        waypoint: { type: integer, minimum: 0 }
        state:
          type: string
          description: The controller's state (`flying`, `hovering`), or its battery cycle's phase (`returning`, `landing`, `swapping`, `taking_off`, `resuming`, `landed`).
        footprint_half: { $ref: '#/components/schemas/Vec2' }
        battery:
          type: number
          minimum: 0
          maximum: 1
          description: State of charge of its battery (absent with `endurance` `"none"`).
    UgvFrame:
      type: object
      required: [position, yaw, state, target, detour]
      properties:
        position: { $ref: '#/components/schemas/Vec2' }
        yaw: { type: number }
        state: { type: string }
        target:
          oneOf:
            - { $ref: '#/components/schemas/Vec2' }
            - { type: 'null' }
        detour:
          oneOf:
            - { $ref: '#/components/schemas/Vec2' }
            - { type: 'null' }
    VictimFrame:
      type: object
      required: [id, tagged, reached]
      properties:
        id: { type: string }
        tagged: { type: boolean }
        reached: { type: boolean }
    GridFrame:
      type: object
      required: [n, bounds, cells]
      properties:
        n: { type: integer, minimum: 1 }
        bounds:
          type: array
          items: { type: number }
          minItems: 4
          maxItems: 4
        cells:
          type: array
          items: { type: number }
          description: |
            `cells[i * n + j]`, i along x; -1 unknown, 0 free … 1 occupied. Empty in a
            `patch`.
        explorer:
          type: object
          description: |
            An explorer's belief beside its grid (explorer teams only). In a `patch`,
            `seen` and `frontiers` are empty: the tiles carry them.
          required: [seen, frontiers, estimates]
          properties:
            seen:
              type: array
              items: { type: integer, minimum: 0, maximum: 1 }
              description: '`seen[i * n + j]`: 1 where the camera has seen the floor well enough.'
            frontiers:
              type: array
              description: Centres of the frontier cells (seen floor next to unseen), m, in row-major cell order.
              items: { type: array, items: { type: number }, minItems: 2, maxItems: 2 }
            estimates:
              type: array
              items:
                type: object
                required: [position, sigma_m, sightings, confirmed, visited]
                properties:
                  position: { type: array, items: { type: number }, minItems: 2, maxItems: 2 }
                  sigma_m: { type: number, minimum: 0 }
                  sightings: { type: integer, minimum: 0 }
                  confirmed: { type: boolean }
                  visited: { type: boolean }
        patch:
          type: boolean
          description: |
            A large grid's changes since the previous grid frame (docs/recordings.md#grids):
            write `tiles` over the grid as of that frame. Absent: a whole grid.
        tiles:
          type: array
          description: With `patch`, the squares that changed.
          items:
            type: object
            required: [i0, j0, ni, nj, cells]
            properties:
              i0: { type: integer, minimum: 0 }
              j0: { type: integer, minimum: 0 }
              ni: { type: integer, minimum: 1 }
              nj: { type: integer, minimum: 1 }
              cells:
                type: array
                items: { type: number }
                description: '`cells[a * nj + b]` is cell `(i0 + a, j0 + b)`.'
              seen:
                type: array
                items: { type: integer, minimum: 0, maximum: 1 }
                description: The explorer's seen layer over the same cells.
              frontiers:
                type: array
                description: |
                  The explorer's frontier cells within the tile (centres, m, row-major):
                  they replace those the tile's square had.
                items: { type: array, items: { type: number }, minItems: 2, maxItems: 2 }
    Frame:
      type: object
      description: |
        One recorded frame (occupancy `grid` only for SLAM and explorer teams: every 10th
        frame; a large grid every 50th, as key frames and patches, docs/recordings.md#grids).
      required: [t, uav, ugv, victims]
      properties:
        t: { type: number, minimum: 0 }
        uav:
          oneOf:
            - { $ref: '#/components/schemas/UavFrame' }
            - { type: 'null' }
        ugv: { $ref: '#/components/schemas/UgvFrame' }
        victims:
          type: array
          items: { $ref: '#/components/schemas/VictimFrame' }
        grid: { $ref: '#/components/schemas/GridFrame' }
        other_uavs:
          type: array
          description: UAVs 1, 2, … of a team of several (absent when none).
          items: { $ref: '#/components/schemas/UavFrame' }
        other_ugvs:
          type: array
          description: UGVs 1, 2, … of a team of several (absent when none).
          items: { $ref: '#/components/schemas/UgvFrame' }
    Event:
      type: object
      description: |
        Something that happened, tagged by `kind`: `victim_detected` (`by`, `victim_id`,
        `position`), `message_sent` / `message_received` / `message_rejected` (`text`),
        `victim_reached` (`victim_id`), `victim_passed_undetected` (`victim_id`),
        `target_abandoned` (`target`, `reason`), `phase_changed` (`agent`: `uav`, `uav1`, …,
        `ugv`, `ugv1`, …; `phase`), `collision`, `duplicate_visit` (`victim_id`, `robot`),
        `battery_low_return` (`battery`: state of charge, `position`: where the UAV broke
        off), `landed_for_swap` (`battery`), `swap_done` (`swaps`: so far).
        In teams of several robots, messages, `victim_reached`, `collision` and the battery
        events carry `robot`.
      required: [kind, t]
      properties:
        kind:
          type: string
          enum: [victim_detected, message_sent, message_received, message_rejected, victim_reached, victim_passed_undetected, target_abandoned, phase_changed, collision, duplicate_visit, battery_low_return, landed_for_swap, swap_done]
        t: { type: number, minimum: 0 }
    Replay:
      type: object
      additionalProperties: false
      required: [mission_id, frame_rate_hz, frames, events]
      properties:
        mission_id: { type: string, format: uuid }
        frame_rate_hz: { type: number }
        frames:
          type: array
          items: { $ref: '#/components/schemas/Frame' }
        events:
          type: array
          items: { $ref: '#/components/schemas/Event' }
    LiveSnapshot:
      type: object
      additionalProperties: false
      required: [type, mission, scenario, frame, events]
      properties:
        type: { const: snapshot }
        mission: { $ref: '#/components/schemas/Mission' }
        scenario:
          oneOf:
            - { $ref: '#/components/schemas/Scenario' }
            - { type: 'null' }
        frame:
          oneOf:
            - { $ref: '#/components/schemas/Frame' }
            - { type: 'null' }
        events:
          type: array
          items: { $ref: '#/components/schemas/Event' }
    LiveFrame:
      allOf:
        - { $ref: '#/components/schemas/Frame' }
        - type: object
          required: [type]
          properties:
            type: { const: frame }
    LiveEvent:
      allOf:
        - { $ref: '#/components/schemas/Event' }
        - type: object
          required: [type]
          properties:
            type: { const: event }
    LiveResult:
      type: object
      additionalProperties: false
      required: [type, status, result, error]
      properties:
        type: { const: result }
        status: { $ref: '#/components/schemas/MissionStatus' }
        result:
          oneOf:
            - { $ref: '#/components/schemas/MissionResult' }
            - { type: 'null' }
        error: { type: [string, 'null'] }
    LiveError:
      type: object
      additionalProperties: false
      required: [type, error]
      properties:
        type: { const: error }
        error: { $ref: '#/components/schemas/Error/properties/error' }
