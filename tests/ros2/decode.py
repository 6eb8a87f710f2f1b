"""Decodes every message of a ROS 2 profile MCAP file with two ROS 2 readers nobody in this project
wrote, and prints what each read as one JSON object (bridge/tests/ros2.rs compares it with the JSON
recording):

- `mcap-ros2-support` (Foxglove's `mcap_ros2` decoder on the `mcap` reader): parses each channel's
  `ros2msg` schema and decodes the CDR;
- `rosbags` (its own MCAP reader, `AnyReader`, with no type store but the file's own schemas).

Also checks each schema against rosbags' ROS 2 Jazzy type store (the real `.msg` definitions): the same
fields, types and constants. Non-finite floats are written as the strings "inf", "-inf", "nan" (JSON has
none). Run by the venv of scripts/setup.sh (`~/.cache/cobotsense/ros2-venv/bin/python`).

Usage: decode.py FILE.mcap
"""

import json
import math
import sys
from pathlib import Path


def plain(value, fields=None):
    """A decoded message (either reader's objects) as plain JSON values. `fields(message)` names a
    message's fields where its object holds more (rosbags' dataclasses hold the constants too)."""
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return value
    if isinstance(value, bytes) and len(value) == 1:  # a `byte` field, where a reader gives bytes
        return value[0]
    if hasattr(value, "tolist"):  # numpy arrays and scalars (rosbags)
        return plain(value.tolist(), fields)
    if isinstance(value, (list, tuple)):
        return [plain(item, fields) for item in value]
    if fields is not None:  # rosbags
        return {name: plain(getattr(value, name), fields) for name in fields(value)}
    if hasattr(value, "__slots__"):  # mcap_ros2
        return {name: plain(getattr(value, name)) for name in value.__slots__}
    raise TypeError(f"cannot show {type(value)!r}")


def with_mcap_ros2(path):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        summary = reader.get_summary()
        channels = [
            {
                "topic": channel.topic,
                "message_encoding": channel.message_encoding,
                "schema_name": summary.schemas[channel.schema_id].name,
                "schema_encoding": summary.schemas[channel.schema_id].encoding,
            }
            for channel in sorted(summary.channels.values(), key=lambda c: c.id)
        ]
        raw_headers = set()
        messages = []
        for _schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            raw_headers.add(message.data[:4].hex())
            messages.append(
                {"topic": channel.topic, "log_time": message.log_time, "message": plain(decoded)}
            )
    return header.profile, channels, sorted(raw_headers), messages


def with_rosbags(path):
    from rosbags.highlevel import AnyReader

    messages = []
    with AnyReader([Path(path)]) as reader:
        types = reader.typestore.fielddefs

        def fields(message):
            return [name for name, _ in types[message.__msgtype__][1]]

        for connection, timestamp, rawdata in reader.messages():
            decoded = reader.deserialize(rawdata, connection.msgtype)
            messages.append(
                {"topic": connection.topic, "log_time": timestamp, "message": plain(decoded, fields)}
            )
    return messages, types


def schema_problems(types):
    """Where a type parsed from the file's schemas differs from ROS 2 Jazzy's own definition."""
    from rosbags.typesys import Stores, get_typestore

    jazzy = get_typestore(Stores.ROS2_JAZZY).fielddefs
    problems = []
    for name, definition in sorted(types.items()):
        if name not in jazzy:
            problems.append(f"{name}: not a ROS 2 Jazzy type")
        elif repr(definition) != repr(jazzy[name]):
            problems.append(f"{name}: {definition!r} != Jazzy's {jazzy[name]!r}")
    return sorted(types), problems


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    profile, channels, cdr_headers, by_mcap_ros2 = with_mcap_ros2(path)
    # rosbags yields in log-time order; mcap_ros2 above in file order: the same order sorted stably.
    by_rosbags, types = with_rosbags(path)
    type_names, problems = schema_problems(types)
    json.dump(
        {
            "profile": profile,
            "channels": channels,
            "cdr_headers": cdr_headers,
            "types": type_names,
            "schema_problems": problems,
            "mcap_ros2": by_mcap_ros2,
            "rosbags": by_rosbags,
        },
        sys.stdout,
    )
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
