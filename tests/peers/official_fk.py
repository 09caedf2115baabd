#!/usr/bin/env python3
"""Reference forward kinematics of the OFFICIAL iCub model (PyPI icub-models,
iCubGazeboV2_5), for the cds_reach kinematics tests only.  The official file is
read from the installed package at run time; nothing of it is copied.

Protocol (JSON on stdin -> JSON on stdout):
  in : {"model": "iCubGazeboV2_5", "frames": ["r_hand_dh_frame", ...],
        "configs": [{"torso_pitch": 0.1, ...}, ...]}     (joints not given = 0)
  out: {"urdf": path, "poses": [{frame: {"p": [x,y,z], "R": [[..],[..],[..]]}}, ...],
        "axes": [{joint: {"point": [..], "dir": [..]}}, ...]}  (root_link frame)

A minimal URDF FK in numpy: T_child = T_parent * origin(xyz, rpy) * Rot(axis, q).
"""
import json
import sys
import xml.etree.ElementTree as ET

import numpy as np


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def axis_angle(axis, q):
    k = np.asarray(axis, float)
    k = k / np.linalg.norm(k)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(q) * kx + (1 - np.cos(q)) * kx @ kx


class Urdf:
    def __init__(self, path):
        root = ET.parse(path).getroot()
        self.joints = {}
        self.parent_joint = {}
        for j in root.findall("joint"):
            o = j.find("origin")
            xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
            rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
            a = j.find("axis")
            axis = [float(v) for v in a.get("xyz").split()] if a is not None else [1, 0, 0]
            t = np.eye(4)
            t[:3, :3] = rpy_matrix(*rpy)
            t[:3, 3] = xyz
            rec = dict(name=j.get("name"), type=j.get("type"), parent=j.find("parent").get("link"),
                       child=j.find("child").get("link"), origin=t, axis=np.array(axis))
            self.joints[rec["name"]] = rec
            self.parent_joint[rec["child"]] = rec

    def link_pose(self, link, q, cache):
        if link in cache:
            return cache[link]
        j = self.parent_joint.get(link)
        if j is None:
            t = np.eye(4)
        else:
            t = self.link_pose(j["parent"], q, cache) @ j["origin"]
            if j["type"] in ("revolute", "continuous"):
                m = np.eye(4)
                m[:3, :3] = axis_angle(j["axis"], q.get(j["name"], 0.0))
                t = t @ m
        cache[link] = t
        return t

    def axis_line(self, joint, q, cache):
        j = self.joints[joint]
        t = self.link_pose(j["parent"], q, cache) @ j["origin"]
        d = t[:3, :3] @ (j["axis"] / np.linalg.norm(j["axis"]))
        return t[:3, 3], d


def main():
    req = json.load(sys.stdin)
    model = req.get("model", "iCubGazeboV2_5")
    path = req.get("urdf")
    if path is None:
        import icub_models
        path = str(icub_models.get_model_file(model))
    u = Urdf(path)
    poses, axes = [], []
    for q in req["configs"]:
        cache = {}
        poses.append({f: {"p": u.link_pose(f, q, cache)[:3, 3].tolist(),
                          "R": u.link_pose(f, q, cache)[:3, :3].tolist()} for f in req.get("frames", [])})
        ax = {}
        for jn in req.get("axes", []):
            p, d = u.axis_line(jn, q, cache)
            ax[jn] = {"point": p.tolist(), "dir": d.tolist()}
        axes.append(ax)
    json.dump({"urdf": path, "poses": poses, "axes": axes}, sys.stdout)


if __name__ == "__main__":
    main()
