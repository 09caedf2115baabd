#!/usr/bin/env python3
"""Loads OUR urdf/icub.urdf in MuJoCo (as the simulator will) and reports joints,
equality constraints (from URDF <mimic>), collisions at the zero posture and body
poses for given configurations. JSON on stdin -> JSON on stdout:
  in : {"urdf": path, "bodies": [...], "configs": [{joint: value}, ...]}
  out: {"njnt", "joints", "equalities", "contacts_at_zero", "poses": [{body: {"p","R"}}]}
"""
import json
import sys

import mujoco
import numpy as np


def camera_axes(urdf, configs):
    """Adds the cameras as the simulator must (body r_eye_camera / l_eye_camera,
    xyaxes="1 0 0 0 -1 0") and returns, per configuration, each camera's viewing direction
    (MuJoCo looks along its -z) and image-up direction (+y) in the root frame."""
    spec = mujoco.MjSpec.from_file(urdf)
    for side in ("r", "l"):
        body = spec.body(f"{side}_eye_camera")
        cam = body.add_camera()
        cam.name = f"{side}_cam"
        cam.alt.type = mujoco.mjtOrientation.mjORIENTATION_XYAXES
        cam.alt.xyaxes = [1, 0, 0, 0, -1, 0]
    m = spec.compile()
    d = mujoco.MjData(m)
    out = []
    for q in configs:
        d.qpos[:] = 0
        for name, v in q.items():
            d.qpos[m.jnt_qposadr[m.joint(name).id]] = v
        mujoco.mj_kinematics(m, d)
        mujoco.mj_camlight(m, d)
        out.append({c: {"view": (-d.cam(c).xmat.reshape(3, 3)[:, 2]).tolist(),
                        "up": d.cam(c).xmat.reshape(3, 3)[:, 1].tolist(),
                        "p": d.cam(c).xpos.tolist()} for c in ("r_cam", "l_cam")})
    return out


def main():
    req = json.load(sys.stdin)
    m = mujoco.MjModel.from_xml_path(req["urdf"])
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    contacts = [[m.body(m.geom_bodyid[c.geom1]).name, m.body(m.geom_bodyid[c.geom2]).name]
                for c in d.contact[:d.ncon]]
    poses = []
    for q in req.get("configs", []):
        d.qpos[:] = 0
        for name, v in q.items():
            d.qpos[m.jnt_qposadr[m.joint(name).id]] = v
        mujoco.mj_kinematics(m, d)
        poses.append({b: {"p": d.body(b).xpos.tolist(), "R": d.body(b).xmat.reshape(3, 3).tolist()}
                      for b in req.get("bodies", [])})
    json.dump({"njnt": int(m.njnt), "joints": [m.joint(i).name for i in range(m.njnt)],
               "equalities": int(m.neq), "contacts_at_zero": contacts,
               "total_mass": float(np.sum(m.body_mass)), "poses": poses,
               "cameras": camera_axes(req["urdf"], req.get("configs", []))}, sys.stdout)


if __name__ == "__main__":
    main()
