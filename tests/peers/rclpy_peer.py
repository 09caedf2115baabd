#!/usr/bin/env python3
"""A real ROS 2 Jazzy peer (rclpy + Fast DDS) for cds_reach's interop tests, bag tests and
transport benchmarks. Every mode prints one JSON object per line on stdout; the last line
is the result. Modes:

  interop SPEC.json   For each entry {topic_in, topic_out, type, value}: publish `value`
                      (built as the rclpy message) on topic_out until `--duration`, and
                      compare every message received on topic_in with `value` field by field.
  graph NODE          Wait for NODE in the graph; report its topics with types and exercise
                      its parameters (list, get, set, a wrong-type set) with the parameter client.
  listen TOPIC TYPE   Count messages (and their stamps' latency) for --duration seconds;
                      with --decode, decode each sensor_msgs/CompressedImage with OpenCV
                      (as image_transport's compressed plugin does) and report the shapes.
  talk TOPIC TYPE     Publish test messages at --rate for --duration seconds (stamp = now).
  send SPEC.json      For each entry {topic, type, value, at}: publish `value` once (reliable),
                      `at` seconds after ready; then wait until --duration.
  tf BASE TIP         Listen to /tf, /tf_static, /robot_description and /icub/joint_states
                      for --duration seconds as a tf2 listener would (tf2_ros is not on PyPI),
                      compose BASE -> TIP from the last /tf whose stamp a joint state has,
                      and report it with those joint values, the frames, rate and age.
"""
import argparse
import array
import importlib
import json
import sys
import time

import rclpy
import rclpy.duration
from rclpy.node import Node
from rclpy.qos import (QoSProfile, ReliabilityPolicy, DurabilityPolicy, HistoryPolicy,
                       qos_profile_sensor_data)


def msg_class(type_name):
    pkg, _, name = type_name.replace('/msg/', '/').partition('/')
    return getattr(importlib.import_module(f'{pkg}.msg'), name)


def to_plain(v):
    """An rclpy message (or field value) as plain JSON-like Python data."""
    if hasattr(v, 'get_fields_and_field_types'):
        return {f: to_plain(getattr(v, f)) for f in v.get_fields_and_field_types()}
    if isinstance(v, (bytes, bytearray)):
        return list(v)
    if isinstance(v, (list, tuple, array.array)) or type(v).__name__ == 'ndarray':
        return [to_plain(x) for x in v]
    if type(v).__module__ == 'numpy':
        return v.item()
    return v


def from_plain(cls, data):
    """Builds an rclpy message of class `cls` from plain data."""
    msg = cls()
    types = cls.get_fields_and_field_types()
    for field, ftype in types.items():
        if field not in data:
            continue
        value = data[field]
        current = getattr(msg, field)
        if hasattr(current, 'get_fields_and_field_types'):
            setattr(msg, field, from_plain(type(current), value))
        elif ftype.startswith('sequence<') and '/' in ftype:
            inner = ftype[len('sequence<'):].rstrip('>').split(',')[0]
            setattr(msg, field, [from_plain(msg_class(inner), x) for x in value])
        elif ftype in ('sequence<uint8>', 'uint8[]') or ftype.startswith('sequence<uint8'):
            setattr(msg, field, bytes(value))
        elif isinstance(value, list) and '[' in ftype and '/' in ftype:
            inner = ftype.split('[')[0]
            setattr(msg, field, [from_plain(msg_class(inner), x) for x in value])
        else:
            setattr(msg, field, value)
    return msg


def diff(a, b, path=''):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in set(a) | set(b):
            d = diff(a.get(k), b.get(k), f'{path}.{k}')
            if d:
                return d
        return None
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return f'{path}: length {len(a)} != {len(b)}'
        for i, (x, y) in enumerate(zip(a, b)):
            d = diff(x, y, f'{path}[{i}]')
            if d:
                return d
        return None
    if a != b:
        return f'{path}: {a!r} != {b!r}'
    return None


def qos_for(name):
    if name == 'sensor':
        return qos_profile_sensor_data
    if name == 'clock':
        return QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
    if name == 'latched':
        return QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)
    if name == 'rosout':
        # rcl's rcl_qos_profile_rosout_default
        return QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL,
                          lifespan=rclpy.duration.Duration(seconds=10))
    return QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)


def emit(obj):
    print(json.dumps(obj), flush=True)


def mode_interop(node, args):
    spec = json.load(open(args.spec))
    results = {}
    pubs = []
    for entry in spec:
        cls = msg_class(entry['type'])
        key = entry['topic_in']
        results[key] = {'type': entry['type'], 'received': 0, 'equal': 0, 'first_diff': None}
        expected = entry['value']

        def cb(msg, key=key, expected=expected):
            r = results[key]
            r['received'] += 1
            d = diff(to_plain(msg), expected)
            if d is None:
                r['equal'] += 1
            elif r['first_diff'] is None:
                r['first_diff'] = d
        node.create_subscription(cls, key, cb, qos_for(entry.get('qos', 'reliable')))
        out = from_plain(cls, expected)
        # Our own check that the rclpy message carries the spec exactly.
        own = diff(to_plain(out), expected)
        if own:
            results[key]['first_diff'] = f'rclpy could not build the value: {own}'
        pubs.append((node.create_publisher(cls, entry['topic_out'], qos_for(entry.get('qos', 'reliable'))), out))
    end = time.time() + args.duration
    next_pub = 0.0
    emit({'ready': True})
    while time.time() < end:
        if time.time() >= next_pub:
            for p, m in pubs:
                p.publish(m)
            next_pub = time.time() + 0.1
        rclpy.spin_once(node, timeout_sec=0.01)
        if args.stop_when_done and all(r['equal'] > 0 for r in results.values()):
            # Keep publishing a little so the other side gets ours too.
            end = min(end, time.time() + 1.0)
    emit({'result': results})


def mode_graph(node, args):
    from rcl_interfaces.srv import ListParameters, GetParameters, SetParameters
    from rcl_interfaces.msg import Parameter, ParameterValue, ParameterType
    target = args.target
    ns, _, name = target.rpartition('/')
    ns = ns or '/'
    deadline = time.time() + args.duration
    seen = False
    while time.time() < deadline and not seen:
        rclpy.spin_once(node, timeout_sec=0.1)
        seen = (name, ns) in node.get_node_names_and_namespaces()
    out = {'node_seen': seen, 'nodes': [f'{n[1].rstrip("/")}/{n[0]}' for n in node.get_node_names_and_namespaces()]}
    time.sleep(0.5)
    rclpy.spin_once(node, timeout_sec=0.1)
    out['topics'] = {t: ty for t, ty in node.get_topic_names_and_types()}

    def call(srv_type, srv, req):
        cli = node.create_client(srv_type, f'{target}/{srv}')
        if not cli.wait_for_service(timeout_sec=10.0):
            return None
        fut = cli.call_async(req)
        rclpy.spin_until_future_complete(node, fut, timeout_sec=10.0)
        return fut.result()

    r = call(ListParameters, 'list_parameters', ListParameters.Request())
    out['param_names'] = list(r.result.names) if r else None
    names = args.params.split(',') if args.params else []
    r = call(GetParameters, 'get_parameters', GetParameters.Request(names=names))
    out['param_values'] = [to_plain(v) for v in r.values] if r else None
    from rcl_interfaces.srv import DescribeParameters
    r = call(DescribeParameters, 'describe_parameters', DescribeParameters.Request(names=names))
    out['param_descriptors'] = [to_plain(d) for d in r.descriptors] if r else None
    if args.set_name:
        if args.set_value.startswith('['):  # a double array, e.g. [0.0,-0.04,0.0]
            values = [float(x) for x in args.set_value.strip('[]').split(',') if x.strip()]
            pv = ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=values)
        else:
            pv = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(args.set_value))
        r = call(SetParameters, 'set_parameters', SetParameters.Request(parameters=[Parameter(name=args.set_name, value=pv)]))
        out['set_ok'] = [to_plain(x) for x in r.results] if r else None
        bad = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value='not a number')
        r = call(SetParameters, 'set_parameters', SetParameters.Request(parameters=[Parameter(name=args.set_name, value=bad)]))
        out['set_wrong_type'] = [to_plain(x) for x in r.results] if r else None
        r = call(GetParameters, 'get_parameters', GetParameters.Request(names=[args.set_name]))
        out['after_set'] = [to_plain(v) for v in r.values] if r else None
    if args.readonly_name:
        pv = ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=1)
        r = call(SetParameters, 'set_parameters', SetParameters.Request(parameters=[Parameter(name=args.readonly_name, value=pv)]))
        out['set_readonly'] = [to_plain(x) for x in r.results] if r else None
    emit({'result': out})


def stamp_latency_ms(node, msg):
    if not hasattr(msg, 'header'):
        return None
    s = msg.header.stamp
    now = time.time_ns()
    return (now - (s.sec * 1_000_000_000 + s.nanosec)) / 1e6


def mode_listen(node, args):
    cls = msg_class(args.type)
    lat = []
    seqs = []
    texts = []
    stamps = []
    count = [0]
    shapes = {}
    decode_failures = [0]

    if args.decode:
        # imported before the subscription exists: a first import inside the callback stalls
        # it for up to a second on a cold machine, and a keep-last-5 reader drops frames then
        import cv2
        import numpy as np

    def decode(msg):
        img = cv2.imdecode(np.frombuffer(bytes(msg.data), dtype=np.uint8), cv2.IMREAD_UNCHANGED)
        if img is None:
            decode_failures[0] += 1
            return
        key = 'x'.join(str(n) for n in img.shape)
        shapes[key] = shapes.get(key, 0) + 1

    def cb(msg):
        count[0] += 1
        if args.decode:
            decode(msg)
        if hasattr(msg, 'header'):
            stamps.append(msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec)
        if hasattr(msg, 'msg') and hasattr(msg, 'level'):
            texts.append(msg.msg)
        l = stamp_latency_ms(node, msg)
        if l is not None:
            lat.append(l)
        if hasattr(msg, 'header') and msg.header.frame_id.isdigit():
            seqs.append(int(msg.header.frame_id))
    node.create_subscription(cls, args.topic, cb, qos_for(args.qos))
    emit({'ready': True})
    end = time.time() + args.duration
    while time.time() < end:
        rclpy.spin_once(node, timeout_sec=0.01)
    emit({'result': {'received': len(lat), 'count': count[0], 'latency_ms': lat, 'seqs': seqs, 'texts': texts,
                     'stamps_ns': stamps, 'shapes': shapes, 'decode_failures': decode_failures[0]}})


def mode_talk(node, args):
    cls = msg_class(args.type)
    pub = node.create_publisher(cls, args.topic, qos_for(args.qos))
    msg = cls()
    if args.type.endswith('CompressedImage'):
        # the size of icub_sim's PNG camera frames (cds_reach probe: COMPRESSED_BYTES)
        msg.format = 'rgb8; png compressed bgr8'
        msg.data = bytes((i * 2654435761 >> 13) & 0xFF for i in range(19200))
    elif args.type.endswith('Image'):
        msg.height, msg.width, msg.encoding, msg.step = 240, 320, 'rgb8', 960
        msg.data = bytes(320 * 240 * 3)
    elif args.type.endswith('JointState'):
        msg.name = [f'joint_{i}' for i in range(41)]
        msg.position = [0.1 * i for i in range(41)]
    emit({'ready': True})
    time.sleep(args.warmup)
    period = 1.0 / args.rate
    n = 0
    start = time.time()
    end = start + args.duration
    while time.time() < end:
        t = time.time_ns()
        if args.type.endswith('Clock'):
            # Sim time: 1 ms per message from 1000 s.
            ns = 1_000_000_000_000 + n * 1_000_000
            msg.clock.sec, msg.clock.nanosec = ns // 1_000_000_000, ns % 1_000_000_000
        else:
            msg.header.stamp.sec = t // 1_000_000_000
            msg.header.stamp.nanosec = t % 1_000_000_000
            msg.header.frame_id = str(n)
        pub.publish(msg)
        n += 1
        nxt = start + n * period
        while time.time() < nxt:
            rclpy.spin_once(node, timeout_sec=max(0.0, min(0.002, nxt - time.time())))
    emit({'result': {'sent': n}})


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def quat_rotate(q, v):
    x, y, z, _ = quat_mul(quat_mul(q, (v[0], v[1], v[2], 0.0)), (-q[0], -q[1], -q[2], q[3]))
    return (x, y, z)


def compose_tf(edges, base, tip):
    """BASE's frame of TIP from child -> (parent, translation, rotation xyzw) edges, or None."""
    t, q = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)
    link, hops = tip, 0
    while link != base:
        if link not in edges or hops > 1000:
            return None
        parent, pt, pq = edges[link]
        r = quat_rotate(pq, t)
        t, q = (pt[0] + r[0], pt[1] + r[1], pt[2] + r[2]), quat_mul(pq, q)
        link, hops = parent, hops + 1
    return t, q


def mode_send(node, args):
    spec = sorted(json.load(open(args.spec)), key=lambda e: e['at'])
    pubs = {}
    for e in spec:
        if e['topic'] not in pubs:
            pubs[e['topic']] = node.create_publisher(msg_class(e['type']), e['topic'], qos_for('reliable'))
    emit({'ready': True})
    start = time.time()
    sent = 0
    for e in spec:
        while time.time() < start + e['at']:
            rclpy.spin_once(node, timeout_sec=0.01)
        pubs[e['topic']].publish(from_plain(msg_class(e['type']), e['value']))
        sent += 1
    while time.time() < start + args.duration:
        rclpy.spin_once(node, timeout_sec=0.01)
    emit({'result': {'sent': sent}})


def mode_tf(node, args):
    import xml.etree.ElementTree as ET
    from tf2_msgs.msg import TFMessage
    from std_msgs.msg import String
    from sensor_msgs.msg import JointState
    from rosgraph_msgs.msg import Clock
    ns = lambda m: m.sec * 1_000_000_000 + m.nanosec
    tf_qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
    static_qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    state = {'static': [], 'description': None, 'tf': [], 'joints': {}, 'clock': None, 'ages_ms': []}

    def on_tf(msg):
        stamp = ns(msg.transforms[0].header.stamp) if msg.transforms else None
        state['tf'].append((stamp, msg))
        state['tf'] = state['tf'][-300:]
        if stamp is not None and state['clock'] is not None:
            state['ages_ms'].append((state['clock'] - stamp) / 1e6)

    def on_joints(msg):
        state['joints'][ns(msg.header.stamp)] = dict(zip(msg.name, msg.position))
        if len(state['joints']) > 300:
            del state['joints'][min(state['joints'])]

    def on_clock(msg):
        state['clock'] = ns(msg.clock)
    node.create_subscription(TFMessage, '/tf', lambda m: on_tf(m), tf_qos)
    node.create_subscription(TFMessage, '/tf_static', lambda m: state['static'].extend(m.transforms), static_qos)
    node.create_subscription(String, '/robot_description', lambda m: state.update(description=m.data), static_qos)
    node.create_subscription(JointState, '/icub/joint_states', on_joints, qos_profile_sensor_data)
    node.create_subscription(Clock, '/clock', on_clock, QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT))
    emit({'ready': True})
    end = time.time() + args.duration
    while time.time() < end:
        rclpy.spin_once(node, timeout_sec=0.01)
    edge = lambda t: (t.header.frame_id, (t.transform.translation.x, t.transform.translation.y,
                                          t.transform.translation.z),
                      (t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w))
    out = {'static_frames': [[t.header.frame_id, t.child_frame_id] for t in state['static']],
           'tf_count': len(state['tf']), 'ages_ms': state['ages_ms']}
    stamps = [s for s, _ in state['tf'] if s is not None]
    if len(stamps) > 1:
        out['tf_rate_hz_sim'] = (len(stamps) - 1) / max(1e-9, (stamps[-1] - stamps[0]) * 1e-9)
    if state['description'] is not None:
        root = ET.fromstring(state['description'])
        out['description_links'] = len(root.findall('link'))
        out['description_joints'] = len(root.findall('joint'))
    matched = [(s, m) for s, m in state['tf'] if s in state['joints']]
    if matched:
        stamp, msg = matched[-1]
        out['moving_frames'] = [t.child_frame_id for t in msg.transforms]
        edges = {t.child_frame_id: edge(t) for t in state['static']}
        edges.update({t.child_frame_id: edge(t) for t in msg.transforms})
        composed = compose_tf(edges, args.base, args.tip)
        if composed is not None:
            out['composed'] = {'stamp_ns': stamp, 'position': list(composed[0]), 'quaternion_xyzw': list(composed[1])}
        out['joints'] = state['joints'][stamp]
    emit({'result': out})


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('mode', choices=['interop', 'graph', 'listen', 'talk', 'tf', 'send'])
    ap.add_argument('rest', nargs='*')
    ap.add_argument('--duration', type=float, default=10.0)
    ap.add_argument('--rate', type=float, default=30.0)
    ap.add_argument('--warmup', type=float, default=1.5)
    ap.add_argument('--qos', default='reliable')
    ap.add_argument('--params', default='')
    ap.add_argument('--set-name', default='')
    ap.add_argument('--set-value', default='0')
    ap.add_argument('--readonly-name', default='')
    ap.add_argument('--stop-when-done', action='store_true')
    ap.add_argument('--node-name', default='rclpy_peer')
    ap.add_argument('--decode', action='store_true')
    args = ap.parse_args()
    rclpy.init()
    node = Node(args.node_name)
    try:
        if args.mode == 'interop':
            args.spec = args.rest[0]
            mode_interop(node, args)
        elif args.mode == 'graph':
            args.target = args.rest[0]
            mode_graph(node, args)
        elif args.mode == 'listen':
            args.topic, args.type = args.rest[0], args.rest[1]
            mode_listen(node, args)
        elif args.mode == 'send':
            args.spec = args.rest[0]
            mode_send(node, args)
        elif args.mode == 'tf':
            args.base, args.tip = args.rest[0], args.rest[1]
            mode_tf(node, args)
        elif args.mode == 'talk':
            args.topic, args.type = args.rest[0], args.rest[1]
            mode_talk(node, args)
    finally:
        node.destroy_node()
        rclpy.shutdown()


if __name__ == '__main__':
    main()
