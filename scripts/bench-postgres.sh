#!/usr/bin/env bash
# Throughput of the shared PostgreSQL queue against SQLite in one process, measured in one
# run on the same cores (issue #13, "Speed"; figures in docs/benchmarks.md):
#  1. one batch of MISSIONS short missions, wall time from submission to done, on
#     a) SQLite: `sar serve --workers W`,
#     b) PostgreSQL: an API-only node + one `sar worker --workers W`,
#     c) PostgreSQL: an API-only node + W `sar worker --workers 1` processes;
#  2. claims per second of the claim statement itself, 8 concurrent clients (pgbench).
# A throwaway cluster is started in a temporary directory (trust auth, 127.0.0.1) and
# stopped at the end. Usage: scripts/bench-postgres.sh [SAR_BINARY] (default: the debug
# build in ${CARGO_TARGET_DIR:-target}); MISSIONS=400 W=2 TIME_LIMIT=15 REPEAT=3 to change.
set -euo pipefail
cd "$(dirname "$0")/.."

SAR=${1:-${CARGO_TARGET_DIR:-target}/debug/sar}
MISSIONS=${MISSIONS:-400}
W=${W:-2}
TIME_LIMIT=${TIME_LIMIT:-15}
REPEAT=${REPEAT:-3}
PGBIN=$(ls -d /usr/lib/postgresql/*/bin | sort -V | tail -1)
[ -x "$SAR" ] || { echo "no sar binary at $SAR" >&2; exit 1; }
[ -x "$PGBIN/initdb" ] || { echo "PostgreSQL is not installed" >&2; exit 1; }

WORK=$(mktemp -d /tmp/sar-bench-pg.XXXXXX)
AS_PG=()
if [ "$(id -u)" = 0 ]; then chown postgres "$WORK"; AS_PG=(runuser -u postgres --); fi
PORT=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  "${AS_PG[@]}" "$PGBIN/pg_ctl" -D "$WORK/data" -m fast stop >/dev/null 2>&1 || true
  rm -rf "$WORK"
}
trap cleanup EXIT
"${AS_PG[@]}" "$PGBIN/initdb" -D "$WORK/data" -A trust -U postgres --no-sync >/dev/null
"${AS_PG[@]}" "$PGBIN/pg_ctl" -D "$WORK/data" -l "$WORK/pg.log" -w \
  -o "-p $PORT -c listen_addresses=127.0.0.1 -k $WORK" start >/dev/null
BASE="postgres://postgres@127.0.0.1:$PORT"
export RUST_LOG=warn,sar_server=info NO_COLOR=1

# Start a node in the background and wait for its ready line; ADDR = its API address.
start_node() { # log marker args...
  local log=$1 marker=$2; shift 2
  "$SAR" "$@" >"$log" 2>&1 &
  PIDS+=($!)
  for _ in $(seq 1 300); do
    if grep -q "$marker" "$log"; then
      ADDR=$(grep -o 'serving on http://[0-9.:]*' "$log" | head -1 | sed 's|serving on http://||' || true)
      return 0
    fi
    sleep 0.05
  done
  echo "node did not start: $*" >&2; cat "$log" >&2; exit 1
}
stop_nodes() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  PIDS=()
}
# Submit the batch to $1 and print the seconds until it is done.
run_batch() {
  python3 - "$1" "$MISSIONS" "$TIME_LIMIT" <<'EOF'
import json, sys, time, urllib.request
api, n, limit = "http://" + sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
body = json.dumps({"scenario": "scenario-1", "count": n // 2, "time_limit_s": limit}).encode()
req = urllib.request.Request(api + "/api/batches", body, {"Content-Type": "application/json"})
t0 = time.monotonic()
batch = json.load(urllib.request.urlopen(req))
while True:
    b = json.load(urllib.request.urlopen(f"{api}/api/batches/{batch['id']}"))
    if b["done"]:
        break
    if time.monotonic() - t0 > 600:
        sys.exit("batch did not finish in 600 s")
    time.sleep(0.05)
assert b["counts"]["finished"] == n, b["counts"]
print(f"{time.monotonic() - t0:.3f}")
EOF
}

echo "sar: $SAR ($(git rev-parse --short HEAD)); $MISSIONS missions of ${TIME_LIMIT} s (scenario-1, both teams); $W cores' worth of workers; $(nproc) CPUs"
for r in $(seq 1 "$REPEAT"); do
  rm -f "$WORK"/s.db*
  start_node "$WORK/s.log" "serving on" serve --bind 127.0.0.1:0 --db "$WORK/s.db" --workers "$W"
  t=$(run_batch "$ADDR"); stop_nodes
  echo "run $r sqlite   1 process × $W workers: ${t} s, $(python3 -c "print(round($MISSIONS/$t,1))") missions/s"

  db="$BASE/b${r}a"; "${AS_PG[@]}" "$PGBIN/createdb" -h 127.0.0.1 -p "$PORT" -U postgres "b${r}a"
  start_node "$WORK/a.log" "serving on" serve --bind 127.0.0.1:0 --db "$db" --workers 0
  api=$ADDR
  start_node "$WORK/w.log" "worker node ready" worker --db "$db" --workers "$W"
  t=$(run_batch "$api"); stop_nodes
  echo "run $r postgres 1 worker process × $W workers: ${t} s, $(python3 -c "print(round($MISSIONS/$t,1))") missions/s"

  db="$BASE/b${r}b"; "${AS_PG[@]}" "$PGBIN/createdb" -h 127.0.0.1 -p "$PORT" -U postgres "b${r}b"
  start_node "$WORK/a.log" "serving on" serve --bind 127.0.0.1:0 --db "$db" --workers 0
  api=$ADDR
  for k in $(seq 1 "$W"); do
    start_node "$WORK/w$k.log" "worker node ready" worker --db "$db" --workers 1
  done
  t=$(run_batch "$api"); stop_nodes
  echo "run $r postgres $W worker processes × 1 worker: ${t} s, $(python3 -c "print(round($MISSIONS/$t,1))") missions/s"
done

# Accepting a 10,000-mission batch (5,000 seeds × both teams) on an API-only node: the
# time of the POST until its 202, three times.
db="$BASE/accept"; "${AS_PG[@]}" "$PGBIN/createdb" -h 127.0.0.1 -p "$PORT" -U postgres accept
start_node "$WORK/x.log" "serving on" serve --bind 127.0.0.1:0 --db "$db" --workers 0 --queue-capacity 40000
python3 - "$ADDR" <<'EOF'
import json, sys, time, urllib.request
body = json.dumps({"scenario": "scenario-1", "count": 5000}).encode()
for _ in range(3):
    req = urllib.request.Request(f"http://{sys.argv[1]}/api/batches", body, {"Content-Type": "application/json"})
    t0 = time.monotonic()
    with urllib.request.urlopen(req) as r:
        assert r.status == 202, r.status
    print(f"10,000-mission batch accepted (202) in {time.monotonic() - t0:.3f} s")
EOF
stop_nodes

# Claims per second of the claim statement (as PgStore::claim runs it), 8 clients, on
# 200,000 queued rows of the real schema (migrated by a node started once).
db="$BASE/claims"; "${AS_PG[@]}" "$PGBIN/createdb" -h 127.0.0.1 -p "$PORT" -U postgres claims
start_node "$WORK/c.log" "serving on" serve --bind 127.0.0.1:0 --db "$db" --workers 0
stop_nodes
"$PGBIN/psql" -q "$db" -c "INSERT INTO missions (id, priority, status, scenario, team, detector, seed, request, time_limit_s, created_at)
  SELECT gen_random_uuid()::text, 0, 'queued', 'scenario-1', 'uav_ugv', 'frame', g, '{}', 1, g FROM generate_series(1, 200000) g"
cat >"$WORK/claim.sql" <<'EOF'
UPDATE missions SET status = 'running', started_at = 0, attempts = attempts + 1,
  claim_token = md5(random()::text), worker = 'bench', node = 'bench', sim_time_s = 0,
  lease_expires_at = now() + make_interval(secs => 30)
WHERE seq = (SELECT seq FROM missions WHERE status = 'queued'
             ORDER BY priority DESC, seq LIMIT 1 FOR UPDATE SKIP LOCKED)
RETURNING id, request, scenario_spec, attempts;
EOF
"$PGBIN/pgbench" -n -c 8 -j 2 -t 10000 -f "$WORK/claim.sql" "$db" 2>&1 | grep -E "^(tps|latency average|number of transactions actually)"
