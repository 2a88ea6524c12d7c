"""An independent reader of a rally recording: the MCAP file opened with the `mcap` and
`mcap-protobuf-support` packages (not the project's code), every message decoded, and checked
against what the caller expects.

Usage: mcap_check.py RECORDING EXPECTED_JSON

EXPECTED_JSON maps each topic to {"schema": NAME, "encoding": "protobuf"|"json",
"rate_hz": R} (messages per simulated second, within 3% and 3 messages), {"min_rate_hz": R}
(at least) or {"count": N} (exactly), and holds "duration_s" (simulated seconds) and "metadata" (keys the `rally` record
must have). Exits 1 with every failure listed.
"""

import json
import sys

from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory


def main() -> int:
    path, expected = sys.argv[1], json.loads(sys.argv[2])
    failures = []
    duration = expected["duration_s"]
    counts, last_time, schemas = {}, {}, {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        factory, decoders = DecoderFactory(), {}
        header = reader.get_header()
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        summary = reader.get_summary()
        for ch in summary.channels.values():
            sc = summary.schemas.get(ch.schema_id)
            schemas[ch.topic] = (sc.name if sc else "", ch.message_encoding, sc.encoding if sc else "")
        # File order, not sorted by the reader: the file itself must be in time order.
        previous = -1
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            topic = channel.topic
            counts[topic] = counts.get(topic, 0) + 1
            if message.log_time < previous:
                failures.append(f"{topic}: log time {message.log_time} before {previous} in file order")
            previous = message.log_time
            if topic in last_time and message.log_time < last_time[topic]:
                failures.append(f"{topic}: log time goes back")
            last_time[topic] = message.log_time
            if channel.message_encoding == "protobuf":
                if schema.id not in decoders:
                    decoders[schema.id] = factory.decoder_for("protobuf", schema)
                decoded = decoders[schema.id](message.data)
                ts = getattr(decoded, "timestamp", None)
                if ts is not None and decoded.HasField("timestamp"):
                    ns = ts.seconds * 1_000_000_000 + ts.nanos
                    if ns != message.log_time:
                        failures.append(f"{topic}: header stamp {ns} != log time {message.log_time}")
            else:
                json.loads(message.data)
            if message.log_time > (duration + 0.01) * 1e9:
                failures.append(f"{topic}: log time {message.log_time} after the run's end")
    if not header.library:
        failures.append("the header names no library")
    rally = meta.get("rally")
    if rally is None:
        failures.append("no `rally` metadata record")
    else:
        for k in expected["metadata"]:
            if k not in rally:
                failures.append(f"metadata `rally` lacks `{k}`")
    for topic, want in expected["topics"].items():
        got = schemas.get(topic)
        if got is None:
            failures.append(f"{topic}: no such channel")
            continue
        name, encoding, schema_encoding = got
        if name != want["schema"]:
            failures.append(f"{topic}: schema {name}, expected {want['schema']}")
        if encoding != want["encoding"]:
            failures.append(f"{topic}: message encoding {encoding}, expected {want['encoding']}")
        expected_schema_encoding = "protobuf" if want["encoding"] == "protobuf" else "jsonschema"
        if schema_encoding != expected_schema_encoding:
            failures.append(f"{topic}: schema encoding {schema_encoding}")
        n = counts.get(topic, 0)
        if "count" in want:
            if n != want["count"]:
                failures.append(f"{topic}: {n} messages, expected {want['count']}")
        elif "min_rate_hz" in want:
            if n < want["min_rate_hz"] * duration:
                failures.append(f"{topic}: {n} messages in {duration} s, fewer than {want['min_rate_hz']} Hz")
        else:
            target = want["rate_hz"] * duration
            if abs(n - target) > 0.03 * target + 3:
                failures.append(f"{topic}: {n} messages in {duration} s, expected {target:.0f} ({want['rate_hz']} Hz)")
    extra = set(schemas) - set(expected["topics"])
    if extra:
        failures.append(f"channels nobody expected: {sorted(extra)}")
    for f in failures:
        print(f)
    print(f"{len(counts)} channels, {sum(counts.values())} messages checked, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
