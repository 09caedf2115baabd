#!/usr/bin/env python3
"""The vision core's stereo pipeline composed from OpenCV, as a reference and a timing peer.

Same images (tests/data/stereo), same parameters (config/vision_pipeline.yaml), same
steps as cds_reach::vision::StereoPipeline, built from OpenCV calls:

  cv2.warpPolar(WARP_POLAR_LOG | INTER_NEAREST)   log-polar 150x150 (rows = angle)
  cv2.inRange on (R/S, G/S, S)                     rg-chromaticity box + brightness
  cv2.morphologyEx(MORPH_OPEN, MORPH_CLOSE), 3x3   on the mask padded cyclically in angle
                                                   (OpenCV has no wrap border for morphology)
  cv2.connectedComponentsWithStats(8-connected)    + labels merged across the angle wrap
  np.bincount with the log-polar area weights      Cartesian area and back-projected centroid
  cv2.triangulatePoints                            DLT from the two projection matrices

No second cue (the Rust timing includes it every 4th cycle, so the ratio is conservative).

Usage:
  python tests/peers/opencv_peer.py            # per-pair outputs as JSON lines + timing summary
  python tests/peers/opencv_peer.py --repeat 50 --json out.json
Timing: one thread (cv2.setNumThreads(1)), best of `--repeat` passes over all pairs, per pair.
"""
import argparse
import json
import math
import os
import sys
import time

import cv2
import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def load_config():
    with open(os.path.join(ROOT, "config", "vision_pipeline.yaml")) as f:
        return yaml.safe_load(f)


class LogPolar:
    """The map of src/vision/log_polar.rs: r(j) = exp(j K) - 1, K = ln(R_max)/N_rho, and the
    sector area of each log-polar pixel for area-weighted back-projection."""

    def __init__(self, width, height, rings, wedges, max_radius=None):
        self.cx, self.cy = (width - 1) / 2, (height - 1) / 2
        self.rings, self.wedges = rings, wedges
        self.max_radius = max_radius or math.hypot(self.cx, self.cy)
        k = math.log(self.max_radius) / rings
        dphi = 2 * math.pi / wedges
        j = np.arange(rings, dtype=np.float64)
        r = np.maximum(np.exp(j * k) - 1, 0)
        r_in, r_out = np.maximum(np.exp((j - 0.5) * k) - 1, 0), np.maximum(np.exp((j + 0.5) * k) - 1, 0)
        phi = np.arange(wedges) * dphi
        self.back_x = (self.cx + np.outer(np.cos(phi), r)).ravel()
        self.back_y = (self.cy + np.outer(np.sin(phi), r)).ravel()
        self.area = np.tile(0.5 * dphi * (r_out ** 2 - r_in ** 2), wedges)
        self.area_x = self.area * self.back_x
        self.area_y = self.area * self.back_y

    def warp(self, img):
        return cv2.warpPolar(img, (self.rings, self.wedges), (self.cx, self.cy), self.max_radius,
                             cv2.WARP_POLAR_LOG | cv2.INTER_NEAREST)


class Classes:
    def __init__(self, config):
        self.labels, self.lower, self.upper = [], [], []
        q = lambda v, f: f(v * 1024) / 1024  # the Rust quantisation of the thresholds
        for c in config["classes"]:
            self.labels.append(c["label"])
            self.lower.append(np.array([q(c["chroma"]["r"][0], math.ceil), q(c["chroma"]["g"][0], math.ceil),
                                        max(math.ceil(3 * c.get("min_brightness", 25.0)), 1)], np.float32))
            self.upper.append(np.array([q(c["chroma"]["r"][1], math.floor), q(c["chroma"]["g"][1], math.floor),
                                        1e9], np.float32))

    def chroma(self, lp_rgb):
        f = lp_rgb.astype(np.float32)
        s = f.sum(axis=2)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / s
        return np.dstack([f[:, :, 0] * inv, f[:, :, 1] * inv, s])


KERNEL = cv2.getStructuringElement(cv2.MORPH_RECT, (3, 3))
PAD = 4  # rows of cyclic padding: 4 operations of radius 1


def open_close(mask):
    padded = np.vstack([mask[-PAD:], mask, mask[:PAD]])
    padded = cv2.morphologyEx(padded, cv2.MORPH_OPEN, KERNEL)
    padded = cv2.morphologyEx(padded, cv2.MORPH_CLOSE, KERNEL)
    return padded[PAD:-PAD]


def biggest_blob(mask, lp, min_area):
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    if n <= 1:
        return None
    # merge labels touching across the angle wrap (row 0 <-> last row, 8-connected)
    parent = list(range(n))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    first, last = labels[0], labels[-1]
    for dj in (-1, 0, 1):
        a = first[max(0, dj):len(first) + min(0, dj)]
        b = last[max(0, -dj):len(last) + min(0, -dj)]
        for la, lb in set(zip(a[(a > 0) & (b > 0)].tolist(), b[(a > 0) & (b > 0)].tolist())):
            ra, rb = find(la), find(lb)
            if ra != rb:
                parent[max(ra, rb)] = min(ra, rb)
    roots = np.array([find(i) for i in range(n)])
    flat = roots[labels.ravel()]
    area = np.bincount(flat, weights=lp.area, minlength=n)
    area[0] = 0
    best = int(np.argmax(area))
    if area[best] < min_area or area[best] <= 0:
        return None
    sx = np.bincount(flat, weights=lp.area_x, minlength=n)[best]
    sy = np.bincount(flat, weights=lp.area_y, minlength=n)[best]
    return {"centroid": [sx / area[best], sy / area[best]], "area_px2": float(area[best])}


def projection(K, cam):
    R = np.array(cam["rotation"])
    o = np.array(cam["position"])
    return K @ np.hstack([R.T, (-R.T @ o)[:, None]])


STAGES = {}


def timed(name, f, *a):
    t0 = time.perf_counter()
    r = f(*a)
    STAGES[name] = STAGES.get(name, 0.0) + time.perf_counter() - t0
    return r


def process_pair(imgs, Ps, lp, classes, config, t=lambda name, f, *a: f(*a)):
    blobs = {}
    for cam in ("left", "right"):
        lpimg = t("warpPolar", lp.warp, imgs[cam])
        ch = t("chromaticity (numpy)", classes.chroma, lpimg)
        for k, label in enumerate(classes.labels):
            mask = t("inRange", cv2.inRange, ch, classes.lower[k], classes.upper[k])
            mask = t("morphologyEx open+close (+wrap pad)", open_close, mask)
            blobs[(cam, label)] = t("connectedComponentsWithStats + wrap merge + weighted moments", biggest_blob,
                                    mask, lp, config.get("min_blob_area_px2", 20.0))
    out = {}
    for label in classes.labels:
        l, r = blobs[("left", label)], blobs[("right", label)]
        pos = None
        if l and r:
            X = t("triangulatePoints", cv2.triangulatePoints,Ps["left"], Ps["right"], np.array(l["centroid"], float).reshape(2, 1),
                                      np.array(r["centroid"], float).reshape(2, 1))
            pos = (X[:3, 0] / X[3, 0]).tolist()
        out[label] = {"left": l, "right": r, "position": pos}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=30)
    ap.add_argument("--json", help="write the per-pair outputs here")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    config = load_config()
    lpc = config.get("log_polar", {})
    lp = LogPolar(config["image_width"], config["image_height"], lpc.get("rings", 150), lpc.get("wedges", 150),
                  lpc.get("max_radius_px"))
    classes = Classes(config)
    data = os.path.join(ROOT, "tests", "data", "stereo")
    meta = json.load(open(os.path.join(data, "pairs.json")))
    i = meta["intrinsics"]
    K = np.array([[i["fx"], 0, i["cx"]], [0, i["fy"], i["cy"]], [0, 0, 1]])
    pairs = []
    for p in meta["pairs"]:
        imgs = {c: cv2.cvtColor(cv2.imread(os.path.join(data, p["cameras"][c]["image"])), cv2.COLOR_BGR2RGB)
                for c in ("left", "right")}
        Ps = {c: projection(K, p["cameras"][c]) for c in ("left", "right")}
        pairs.append((p["name"], imgs, Ps))
    results = {name: process_pair(imgs, Ps, lp, classes, config) for name, imgs, Ps in pairs}
    best = float("inf")
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        for _, imgs, Ps in pairs:
            process_pair(imgs, Ps, lp, classes, config)
        best = min(best, (time.perf_counter() - t0) / len(pairs))
    for _, imgs, Ps in pairs * 5:
        process_pair(imgs, Ps, lp, classes, config, timed)
    stages = {k: 1000 * v / (5 * len(pairs)) for k, v in STAGES.items()}
    summary = {"opencv": cv2.__version__, "pairs": len(pairs), "threads": cv2.getNumThreads(),
               "best_ms_per_pair": 1000 * best, "stage_ms_per_pair": stages}
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"summary": summary, "results": results}, f, indent=1)
    for name, r in results.items():
        print(json.dumps({"pair": name, **r}))
    print(json.dumps({"summary": summary}))
    print(f"OpenCV {cv2.__version__} pipeline: {1000 * best:.3f} ms per pair (one thread, best of {args.repeat})",
          file=sys.stderr)
    for k, v in stages.items():
        print(f"  {k}: {v:.3f} ms per pair", file=sys.stderr)


if __name__ == "__main__":
    main()
