#!/usr/bin/env python3
"""Read a cds_reach model file (YAML or JSON, docs/model_format.md) with plain
Python and evaluate its regression with the `gmr` package.

Usage: python peers/eval_model.py MODEL POINTS.csv
POINTS.csv: one input per row (header allowed). Prints CSV rows: inputs, outputs.
For a dynamics model the inputs are states; the attractor is subtracted first.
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
    y = gmm.predict(np.arange(n_in), q)
    for xi, yi in zip(x, y):
        print(",".join(repr(float(v)) for v in list(xi) + list(yi)))


if __name__ == "__main__":
    main()
