#!/usr/bin/env python3
"""Read a cds_reach model file (YAML or JSON, docs/model_format.md) with plain
Python and evaluate its regression with the `gmr` package.

Usage: python peers/eval_model.py MODEL POINTS.csv
POINTS.csv: one input per row (header allowed). Prints CSV rows: inputs, outputs.
For a dynamics model the inputs are states; the attractor is subtracted first. A dynamics
model with a `warp` (locally weighted translations phi) is evaluated as
J_phi(y)^-1 gmr(phi(y)), with phi and its Jacobian J_phi written out here in full.
"""
import json
import sys

import numpy as np
from gmr import GMM


def load(path):
    with open(path) as f:
        if path.endswith(".json"):
            return json.load(f)
        import yaml
        return yaml.safe_load(f)


def phi_and_jacobian(warp, y):
    """phi(y) = psi_N(...psi_1(y)) - psi_N(...psi_1(0)), psi(y) = y + exp(-rho^2 |y - c|^2) v."""
    def forward(p):
        p = np.array(p, dtype=float)
        jac = np.eye(len(p))
        for t in warp:
            c, v, rho = np.array(t["center"]), np.array(t["vector"]), t["rho"]
            k = np.exp(-rho * rho * np.sum((p - c) ** 2))
            jac = (np.eye(len(p)) - 2.0 * rho * rho * k * np.outer(v, p - c)) @ jac
            p = p + k * v
        return p, jac
    z, jac = forward(y)
    origin, _ = forward(np.zeros(len(y)))
    return z - origin, jac


def warped_velocity(gmm, warp, y):
    z, jac = phi_and_jacobian(warp, y)
    f = gmm.predict(np.arange(len(y)), z[None, :])[0]
    return np.linalg.solve(jac, f)


def main():
    model = load(sys.argv[1])
    assert model["format"] == "cds_reach.gmm_model" and model["version"] == 1, "unsupported model file"
    g = model["gmm"]
    gmm = GMM(n_components=len(g["priors"]), priors=np.array(g["priors"]),
              means=np.array(g["means"]), covariances=np.array(g["covariances"]))
    n_in = len(model["state"]["input"]["names"])
    pts = []
    with open(sys.argv[2]) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            try:
                pts.append([float(v) for v in line.split(",")])
            except ValueError:
                continue  # header
    x = np.array(pts)
    q = x - np.array(model["attractor"]) if model["kind"] == "dynamics" else x
    warp = model.get("warp") or []
    if not warp:
        y = gmm.predict(np.arange(n_in), q)
    else:
        y = np.array([warped_velocity(gmm, warp, qi) for qi in q])
    for xi, yi in zip(x, y):
        print(",".join(repr(float(v)) for v in list(xi) + list(yi)))


if __name__ == "__main__":
    main()
