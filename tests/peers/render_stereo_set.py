#!/usr/bin/env python3
"""Renders the stereo test set of the vision core with MuJoCo itself.

Scene: urdf/icub.urdf (root frame = world: x backward, y right, z up) + a table + a red
"wine glass" target (cylinder r 3 cm, h 5 cm, topped by a sphere r 3 cm) + a green
"champagne glass" obstacle (cylinder r 2 cm, h 16 cm), 10 cm apart on a line parallel to
the coronal plane (seed 002 §2.2 scene, iCub scale), 0.2-0.5 m in front of the eyes.

Cameras: inside bodies r_eye_camera / l_eye_camera, xyaxes="1 0 0 0 -1 0" (urdf/README.md),
fovy = 50 deg at 320x240 -> fx = fy = 120 / tan(25 deg) = 257.34 px, cx = 159.5, cy = 119.5
(pixel centres at integer coordinates; MuJoCo's frustum is symmetric).

Head: per pair a fixation point (the target, the obstacle, or a point offset from the
target for eccentric views) is fixated by solving neck pitch/yaw, eyes tilt, version and
vergence (r_eye_pan = version - vergence/2, l_eye_pan = version + vergence/2) for zero
retinal angles in both cameras (bounded least squares; a small pull toward centred eyes so
that the neck takes most of the motion, like the iCub gaze controller).

Writes tests/data/stereo/pNN_{left,right}.png and tests/data/stereo/pairs.json with, per
pair, the camera poses (optical frame, from MuJoCo's cam_xpos / cam_xmat), the ground-truth
object reference points (volume centroids) and their exact projections, and from MuJoCo's
segmentation rendering each object's exact silhouette centroid and area per camera and the
"silhouette point" (those centroids triangulated): the reference of a perfect blob detector,
which differs from the volume centroid by the perspective of the silhouette (about 1-2 cm
for the 16 cm tall obstacle seen from above).

Usage: MUJOCO_GL=osmesa /work/main/.venv/bin/python tests/peers/render_stereo_set.py \
           --urdf /work/main/urdf/icub.urdf --out tests/data/stereo
"""
import argparse
import json
import math
import os
import time

import mujoco
import numpy as np
from PIL import Image
from scipy.optimize import least_squares

WIDTH, HEIGHT, FOVY_DEG = 320, 240, 50.0
FY = (HEIGHT / 2) / math.tan(math.radians(FOVY_DEG) / 2)
INTRINSICS = {"fx": FY, "fy": FY, "cx": (WIDTH - 1) / 2, "cy": (HEIGHT - 1) / 2}
# MuJoCo camera frame (looks along -z, y up) -> optical frame (z out of the lens, y down)
MJ_TO_OPTICAL = np.diag([1.0, -1.0, -1.0])

TARGET_R, TARGET_CYL_H = 0.03, 0.05
OBSTACLE_R, OBSTACLE_H = 0.02, 0.16
TABLE_TOP_Z = 0.0
PEDESTAL_H = 0.16


def target_centroid_height():
    """Height above the base of the target's volume centroid (cylinder + upper hemisphere)."""
    v_cyl = math.pi * TARGET_R ** 2 * TARGET_CYL_H
    v_hem = 2.0 / 3.0 * math.pi * TARGET_R ** 3
    return (v_cyl * TARGET_CYL_H / 2 + v_hem * (TARGET_CYL_H + 3 * TARGET_R / 8)) / (v_cyl + v_hem)


def build_model(urdf):
    spec = mujoco.MjSpec.from_file(urdf)
    for side, name in (("r", "right"), ("l", "left")):
        cam = spec.body(f"{side}_eye_camera").add_camera()
        cam.name = name
        cam.alt.type = mujoco.mjtOrientation.mjORIENTATION_XYAXES
        cam.alt.xyaxes = [1, 0, 0, 0, -1, 0]
        cam.fovy = FOVY_DEG
    spec.visual.global_.offwidth = 640
    spec.visual.global_.offheight = 480
    spec.visual.map.znear = 0.02
    wb = spec.worldbody
    wb.add_light(pos=[-0.4, 0.3, 1.6], dir=[0.2, -0.2, -1.0], diffuse=[0.55, 0.55, 0.55], castshadow=False)
    wb.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[2, 2, 0.1], pos=[0, 0, -0.6], rgba=[0.35, 0.35, 0.38, 1])
    wb.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.3, 0.45, 0.01], pos=[-0.45, 0, TABLE_TOP_Z - 0.01],
                rgba=[0.62, 0.58, 0.52, 1], contype=0, conaffinity=0)
    # movable props (mocap): pedestal, target, obstacle; origin at the base centre
    ped = wb.add_body(name="pedestal", mocap=True)
    ped.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.07, 0.12, PEDESTAL_H / 2], pos=[0, 0, -PEDESTAL_H / 2],
                 rgba=[0.55, 0.55, 0.55, 1], contype=0, conaffinity=0)
    tgt = wb.add_body(name="target", mocap=True)
    red = [0.85, 0.08, 0.06, 1]
    tgt.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[TARGET_R, TARGET_CYL_H / 2, 0],
                 pos=[0, 0, TARGET_CYL_H / 2], rgba=red, contype=0, conaffinity=0)
    tgt.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[TARGET_R, 0, 0], pos=[0, 0, TARGET_CYL_H],
                 rgba=red, contype=0, conaffinity=0)
    obs = wb.add_body(name="obstacle", mocap=True)
    obs.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[OBSTACLE_R, OBSTACLE_H / 2, 0],
                 pos=[0, 0, OBSTACLE_H / 2], rgba=[0.08, 0.75, 0.12, 1], contype=0, conaffinity=0)
    return spec.compile()


def optical_pose(d, cam):
    R = d.cam(cam).xmat.reshape(3, 3) @ MJ_TO_OPTICAL
    return d.cam(cam).xpos.copy(), R


def retinal_angles(d, cam, p):
    o, R = optical_pose(d, cam)
    q = R.T @ (p - o)
    return [math.atan2(q[0], q[2]), math.atan2(q[1], q[2])]


def set_head(m, d, x):
    neck_pitch, neck_yaw, eyes_tilt, version, vergence = x
    for name, v in (("neck_pitch", neck_pitch), ("neck_yaw", neck_yaw), ("eyes_tilt", eyes_tilt),
                    ("r_eye_pan", version - vergence / 2), ("l_eye_pan", version + vergence / 2)):
        d.qpos[m.jnt_qposadr[m.joint(name).id]] = v
    mujoco.mj_kinematics(m, d)
    mujoco.mj_camlight(m, d)


def fixate(m, d, point):
    """Head joints whose two optical axes meet at `point` (module doc)."""
    def residual(x):
        set_head(m, d, x)
        r = retinal_angles(d, "right", point) + retinal_angles(d, "left", point)
        return r + [0.05 * x[2], 0.05 * x[3]]
    rng = lambda j: m.jnt_range[m.joint(j).id]
    lo = [rng("neck_pitch")[0], rng("neck_yaw")[0], rng("eyes_tilt")[0], -0.8, 0.0]
    hi = [rng("neck_pitch")[1], rng("neck_yaw")[1], rng("eyes_tilt")[1], 0.8, 0.8]
    sol = least_squares(residual, x0=[-0.3, 0.0, -0.2, 0.0, 0.15], bounds=(lo, hi), xtol=1e-12, ftol=1e-12)
    set_head(m, d, sol.x)
    err = max(abs(a) for a in retinal_angles(d, "right", point) + retinal_angles(d, "left", point))
    return sol.x, err


def project(d, cam, p):
    o, R = optical_pose(d, cam)
    q = R.T @ (p - o)
    return [INTRINSICS["cx"] + INTRINSICS["fx"] * q[0] / q[2], INTRINSICS["cy"] + INTRINSICS["fy"] * q[1] / q[2]]


def pair_plan():
    """(target base xyz, on the pedestal?, what to fixate, offset of the fixation point at
    0.4 m, scaled with the distance so that eccentric views stay in the field of view)."""
    plans = []
    placements = [([-0.27, 0.00, TABLE_TOP_Z + PEDESTAL_H], True), ([-0.28, 0.03, TABLE_TOP_Z], False),
                  ([-0.36, -0.04, TABLE_TOP_Z], False), ([-0.46, 0.02, TABLE_TOP_Z], False)]
    offsets = [[0.0, 0.05, 0.03], [0.0, -0.09, -0.05], [0.0, -0.13, 0.05], [0.04, 0.12, -0.07],
               [0.0, 0.02, -0.02]]
    for i, (base, ped) in enumerate(placements):
        plans.append((base, ped, "target", [0, 0, 0]))
        plans.append((base, ped, "obstacle", [0, 0, 0]))
        for j in range(3):
            plans.append((base, ped, "target", offsets[(i + j) % len(offsets)]))
    return plans


def surface_points(name, p):
    """Points on the object's surface around its reference point p (for the visibility flag)."""
    pts = []
    if name == "target":
        base = p - [0, 0, target_centroid_height()]
        for a in np.linspace(0, 2 * math.pi, 16, endpoint=False):
            c = [TARGET_R * math.cos(a), TARGET_R * math.sin(a), 0]
            pts += [base + c, base + c + [0, 0, TARGET_CYL_H]]
        pts.append(base + [0, 0, TARGET_CYL_H + TARGET_R])
    else:
        base = p - [0, 0, OBSTACLE_H / 2]
        for a in np.linspace(0, 2 * math.pi, 16, endpoint=False):
            c = [OBSTACLE_R * math.cos(a), OBSTACLE_R * math.sin(a), 0]
            pts += [base + c, base + c + [0, 0, OBSTACLE_H]]
    return pts


def fully_visible(d, name, p, margin=2.0):
    for cam in ("left", "right"):
        for q in surface_points(name, p):
            u, v = project(d, cam, q)
            if not (margin <= u <= WIDTH - 1 - margin and margin <= v <= HEIGHT - 1 - margin):
                return False
    return True


def silhouette_point(cams, sil):
    """Midpoint of closest approach of the rays through the exact silhouette centroids (the
    point a perfect blob detector would triangulate), or None."""
    if sil["left"] is None or sil["right"] is None:
        return None
    rays = []
    for cam in ("right", "left"):
        u, v = sil[cam]["centroid"]
        dc = np.array([(u - INTRINSICS["cx"]) / INTRINSICS["fx"], (v - INTRINSICS["cy"]) / INTRINSICS["fy"], 1.0])
        R = np.array(cams[cam]["rotation"])
        dw = R @ dc
        rays.append((np.array(cams[cam]["position"]), dw / np.linalg.norm(dw)))
    (o_r, d_r), (o_l, d_l) = rays
    w = o_r - o_l
    b, dd, e = d_r @ d_l, d_r @ w, d_l @ w
    s = (b * e - dd) / (1 - b * b)
    t = (e - b * dd) / (1 - b * b)
    return ((o_r + s * d_r + o_l + t * d_l) / 2).tolist()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--urdf", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "urdf", "icub.urdf"))
    ap.add_argument("--out", default="tests/data/stereo")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    m = build_model(args.urdf)
    d = mujoco.MjData(m)
    renderer = mujoco.Renderer(m, HEIGHT, WIDTH)
    seg_renderer = mujoco.Renderer(m, HEIGHT, WIDTH)
    seg_renderer.enable_segmentation_rendering()
    object_geoms = {name: [g for g in range(m.ngeom) if m.geom_bodyid[g] == m.body(name).id]
                    for name in ("target", "obstacle")}
    zc = target_centroid_height()
    pairs = []
    t_render = 0.0
    for k, (base, ped, what, off) in enumerate(pair_plan()):
        base = np.array(base, float)
        obstacle_base = base + np.array([0.0, 0.10, 0.0])  # toward the right hand
        d.mocap_pos[m.body("target").mocapid[0]] = base
        d.mocap_pos[m.body("obstacle").mocapid[0]] = obstacle_base
        d.mocap_pos[m.body("pedestal").mocapid[0]] = (base + obstacle_base) / 2 if ped else [5.0, 5.0, -5.0]
        objects = {"target": base + [0, 0, zc], "obstacle": obstacle_base + [0, 0, OBSTACLE_H / 2]}
        distance = np.linalg.norm(objects[what] - [-0.062, 0.0, 0.346])  # from between the eyes
        fix_point = objects[what] + np.array(off, float) * distance / 0.4
        x, err = fixate(m, d, fix_point)
        mujoco.mj_forward(m, d)
        cams = {}
        images = {}
        silhouettes = {}
        for cam in ("left", "right"):
            t0 = time.perf_counter()
            renderer.update_scene(d, camera=cam)
            images[cam] = renderer.render()
            t_render += time.perf_counter() - t0
            seg_renderer.update_scene(d, camera=cam)
            seg = seg_renderer.render()
            for name, geoms in object_geoms.items():
                ys, xs = np.nonzero(np.isin(seg[:, :, 0], geoms) & (seg[:, :, 1] == int(mujoco.mjtObj.mjOBJ_GEOM)))
                silhouettes.setdefault(name, {})[cam] = (
                    {"centroid": [float(xs.mean()), float(ys.mean())], "area_px": int(xs.size)} if xs.size else None)
            o, R = optical_pose(d, cam)
            cams[cam] = {"position": o.tolist(), "rotation": R.tolist(),
                         "mujoco_cam_xpos": d.cam(cam).xpos.tolist(),
                         "mujoco_cam_xmat": d.cam(cam).xmat.tolist()}
            name = f"p{k:02d}_{cam}.png"
            Image.fromarray(images[cam]).save(os.path.join(args.out, name), optimize=True)
            cams[cam]["image"] = name
        pairs.append({
            "name": f"p{k:02d}",
            "fixated_object": what if not any(off) else None,
            "fixation_point": fix_point.tolist(),
            "fixation_residual_rad": err,
            "head": dict(zip(["neck_pitch", "neck_yaw", "eyes_tilt", "eyes_version", "eyes_vergence"], x.tolist())),
            "cameras": cams,
            "objects": {name: {"position": p.tolist(),
                               "projected": {c: project(d, c, p) for c in ("left", "right")},
                               "distance_right_m": float(np.linalg.norm(p - np.array(cams["right"]["position"]))),
                               "fully_visible": fully_visible(d, name, p),
                               "silhouette": silhouettes[name],
                               "silhouette_point": silhouette_point(cams, silhouettes[name])}
                        for name, p in objects.items()},
        })
        print(f"p{k:02d} fixate {what}+{off}: residual {err:.2e} rad, target at "
              f"{pairs[-1]['objects']['target']['distance_right_m']:.3f} m, projected right "
              f"{[round(v, 1) for v in pairs[-1]['objects']['target']['projected']['right']]}, visible "
              f"{[pairs[-1]['objects'][o]['fully_visible'] for o in ('target', 'obstacle')]}")
    meta = {"width": WIDTH, "height": HEIGHT, "fovy_deg": FOVY_DEG, "intrinsics": INTRINSICS,
            "frame": "root_link (x backward, y right, z up); camera rotation columns = optical x (image right), "
                     "y (image down), z (optical axis) in the root frame",
            "object_reference_point": "volume centroid (target: cylinder + upper hemisphere; obstacle: cylinder)",
            "mujoco": mujoco.__version__, "pairs": pairs}
    with open(os.path.join(args.out, "pairs.json"), "w") as f:
        json.dump(meta, f, indent=1)
    print(f"{len(pairs)} pairs, {1000 * t_render / (2 * len(pairs)):.1f} ms per rendered frame")


if __name__ == "__main__":
    main()
