#!/usr/bin/env python3
"""Reads a rosbag2 bag with third-party readers and prints it as JSON on stdout:
{"rosbags": [{topic, type, log_time, value}, ...], "mcap_ros2": [{topic, type, log_time, value}, ...]}
or, with `--counts`, {"rosbags_counts": {topic: messages}} (every message deserialised).

- rosbags (pure Python rosbag2 reader) with the message definitions stored in the bag;
- mcap + mcap-ros2-support, which decode with the `ros2msg` schemas in the MCAP file.
"""
import json
import sys
from pathlib import Path


def plain(v):
    if hasattr(v, '__dataclass_fields__'):
        return {k: plain(getattr(v, k)) for k in v.__dataclass_fields__ if k != '__msgtype__'}
    if hasattr(v, 'tolist'):
        return v.tolist()
    if isinstance(v, (bytes, bytearray)):
        return list(v)
    if isinstance(v, (list, tuple)):
        return [plain(x) for x in v]
    if hasattr(v, '__slots__') and not isinstance(v, (int, float, str, bool)):
        return {k: plain(getattr(v, k)) for k in v.__slots__}
    return v


def read_rosbags(folder):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    out = []
    with AnyReader([Path(folder)], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        for conn, t, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            out.append({'topic': conn.topic, 'type': conn.msgtype, 'log_time': t, 'value': plain(msg)})
    return out


def read_mcap(folder):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    out = []
    files = sorted(Path(folder).glob('*.mcap'))
    for f in files:
        with open(f, 'rb') as fh:
            reader = make_reader(fh, decoder_factories=[DecoderFactory()])
            for schema, channel, message, decoded in reader.iter_decoded_messages():
                out.append({'topic': channel.topic, 'type': schema.name, 'log_time': message.log_time,
                            'value': plain(decoded)})
    return out


def count_rosbags(folder):
    """Messages per topic, each deserialised (not printed: camera bags are large)."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    counts = {}
    with AnyReader([Path(folder)], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        for conn, t, raw in reader.messages():
            reader.deserialize(raw, conn.msgtype)
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
    return counts


if __name__ == '__main__':
    folder = sys.argv[1]
    if len(sys.argv) > 2 and sys.argv[2] == '--counts':
        print(json.dumps({'rosbags_counts': count_rosbags(folder)}))
    else:
        print(json.dumps({'rosbags': read_rosbags(folder), 'mcap_ros2': read_mcap(folder)}))
