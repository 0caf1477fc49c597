#!/usr/bin/env python3
"""Where an MCAP file's bytes go (docs/recordings.md#size-and-speed): per topic, its messages,
their bytes as written (JSON) and those bytes compressed on their own at zstd level 1 (the
file's chunks mix topics, so the parts add up to about the file), and the message index's
16 bytes a message. Needs the `mcap` and `zstandard` packages (the CI venv has them).

    .ci/venv/bin/python scripts/mcap-topics.py run.mcap
"""
import collections
import sys

import zstandard
from mcap.reader import make_reader

raw = collections.Counter()
count = collections.Counter()
packed = collections.Counter()
streams = {}
with open(sys.argv[1], "rb") as f:
    for _schema, channel, message in make_reader(f).iter_messages(log_time_order=False):
        t = channel.topic
        raw[t] += len(message.data)
        count[t] += 1
        if t not in streams:
            streams[t] = zstandard.ZstdCompressor(level=1).compressobj()
        packed[t] += len(streams[t].compress(message.data))
for t, s in streams.items():
    packed[t] += len(s.flush())
print(f"{'topic':24} {'messages':>8} {'JSON MB':>10} {'zstd MB':>9} {'index MB':>9}")
for t in sorted(raw, key=lambda t: -packed[t]):
    print(f"{t:24} {count[t]:8d} {raw[t] / 1e6:10.2f} {packed[t] / 1e6:9.2f} {count[t] * 16 / 1e6:9.2f}")
print(f"{'all':24} {sum(count.values()):8d} {sum(raw.values()) / 1e6:10.2f} "
      f"{sum(packed.values()) / 1e6:9.2f} {sum(count.values()) * 16 / 1e6:9.2f}")
