#!/usr/bin/env python3
"""Refine the link lengths (DH a, d) of the published iKin v2 tables to the
geometry of the official iCubGazeboV2_5 model (v2.5 CAD), keeping the published
twists and offsets (the joint-axis directions already agree exactly).

With the joint angles fixed, every DH frame origin is linear in the (a, d) of
the links before it, so the fit is linear least squares: the official joint-axis
lines must pass through our DH frame origins (each joint rotates about the z of
the previous DH frame), and the official r_hand_dh_frame origin must be our
arm end-effector.  We solve for the smallest change from the published values.

Prints the refined tables (pasted into urdf/gen_icub_urdf.py with provenance).
Needs the venv with icub-models (reference data only, read at run time).
"""
import importlib.util
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from official_fk import Urdf  # noqa: E402

spec = importlib.util.spec_from_file_location("gen", os.path.join(HERE, "gen_icub_urdf.py"))
gen = importlib.util.module_from_spec(spec)
spec.loader.exec_module(gen)


def dh(a, d, alpha, off, q):
    return np.array(gen.mat_mul(gen.rot_z(q), gen.dh_tail(a, d, alpha, off)))


def frames(h0, links, q):
    """DH frames F_-1 (= h0), F_0, ... for link rows (a, d, alpha, off) and angles q."""
    out = [np.array(h0, float)]
    for (a, d, al, off), qi in zip(links, q):
        out.append(out[-1] @ dh(a, d, al, off, qi))
    return out


def fit(branch_rows, joint_names, official, tip_frame, configs, fixed_prefix):
    """branch_rows: list of (a, d, alpha, off) for the torso-yaw link and the limb links.
    fixed_prefix: the two torso rows (not fitted). Returns refined rows and residuals."""
    n = len(branch_rows)
    x0 = np.array([v for r in branch_rows for v in (r[0], r[1])])

    def residual(x):
        rows = [(x[2 * i], x[2 * i + 1], r[2], r[3]) for i, r in enumerate(branch_rows)]
        res = []
        for q in configs:
            qv = [q.get(j, 0.0) for j in ["torso_pitch", "torso_roll", "torso_yaw"] + joint_names]
            fr = frames(gen.H0, list(fixed_prefix) + rows, qv)
            cache = {}
            # joint k (k >= 3 in qv) rotates about z of fr[k]
            for k, jn in enumerate(joint_names):
                p, d = official.axis_line(jn, q, cache)
                o = fr[k + 3][:3, 3]
                w = o - p
                res.extend(w - (w @ d) * d)
            if tip_frame is not None:
                res.extend(fr[-1][:3, 3] - official.link_pose(tip_frame, q, cache)[:3, 3])
        return np.array(res)

    r0 = residual(x0)
    jac = np.zeros((len(r0), len(x0)))
    for i in range(len(x0)):
        dx = np.zeros_like(x0)
        dx[i] = 1e-6
        jac[:, i] = (residual(x0 + dx) - r0) / 1e-6
    delta, *_ = np.linalg.lstsq(jac, -r0, rcond=None)
    x = x0 + delta
    r1 = residual(x)
    rows = [(round(x[2 * i], 6), round(x[2 * i + 1], 6), r[2], r[3]) for i, r in enumerate(branch_rows)]
    return rows, np.abs(r0).max(), np.abs(r1).max()


def main():
    import icub_models
    official = Urdf(str(icub_models.get_model_file("iCubGazeboV2_5")))
    rng = np.random.default_rng(7)
    names = ["torso_pitch", "torso_roll", "torso_yaw", "neck_pitch", "neck_roll", "neck_yaw"]
    arm = ["shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_prosup", "wrist_pitch", "wrist_yaw"]
    configs = []
    for _ in range(25):
        q = {n: rng.uniform(-0.5, 0.5) for n in names}
        for s in "rl":
            for a in arm:
                q[f"{s}_{a}"] = rng.uniform(-0.5, 0.5) + (0.8 if a == "elbow" else 0.0)
        configs.append(q)
    prefix = [r[1:5] for r in gen.TORSO]
    report = {}
    for side, rows, yaw in (("r", gen.RIGHT_ARM, gen.TAIL_YAW_RIGHT_ARM), ("l", gen.LEFT_ARM, gen.TAIL_YAW_LEFT_ARM)):
        branch = [yaw] + [r[1:5] for r in rows]
        fitted, before, after = fit(branch, [f"{side}_{a}" for a in arm], official,
                                    f"{side}_hand_dh_frame", configs, prefix)
        report[f"{side}_arm"] = {"rows": fitted, "max_residual_before_m": before, "max_residual_after_m": after}
    # neck: fit torso-yaw head tail + neck pitch/roll links to the three neck axes; the
    # neck-yaw link (eyes) has no official counterpart and keeps its published values.
    branch = [gen.TAIL_YAW_HEAD] + [r[1:5] for r in gen.NECK]
    fitted, before, after = fit(branch, ["neck_pitch", "neck_roll", "neck_yaw"], official, None, configs, prefix)
    fitted[-1] = gen.NECK[-1][1:5]
    report["head"] = {"rows": fitted, "max_residual_before_m": before, "max_residual_after_m": after}
    json.dump(report, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
