#!/usr/bin/env bash
# Bounded load run of the service on loopback (issue 6): 5,000 missions as batches while
# 50 wrk connections read mission status and 50 WebSocket viewers watch; prints
# throughput, latency percentiles, memory and the exactly-once check.
#
#   scripts/load.sh                      # the full run (release build)
#   SAR_LOAD_MISSIONS=1000 SAR_LOAD_WRK_SECONDS=20 scripts/load.sh   # a shorter one
#
# Needs `wrk` (Debian/Ubuntu: apt-get install wrk); without it the wrk figures are
# skipped. Knobs: SAR_LOAD_MISSIONS, SAR_LOAD_BATCH, SAR_LOAD_TIME_LIMIT_S,
# SAR_LOAD_VIEWERS, SAR_LOAD_WRK_SECONDS (see server/benches/load.rs).
set -euo pipefail
cd "$(dirname "$0")/.."
exec timeout "${SAR_LOAD_TIMEOUT_S:-3600}" cargo bench -p sar-server --bench load
