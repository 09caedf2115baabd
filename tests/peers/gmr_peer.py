#!/usr/bin/env python3
"""Reference GMR with the `gmr` package (gmr==2.0.3) for the Rust equivalence test.

stdin: JSON {"priors": [K], "means": [K][D], "covariances": [K][D][D],
             "inputs": [i...], "points": [N][len(inputs)]}
stdout: JSON {"outputs": [o...], "predictions": [N][D - len(inputs)]}
Outputs are the complement of the inputs in ascending order (gmr's convention).
"""
import json
import sys

import numpy as np
from gmr import GMM


def main():
    req = json.load(sys.stdin)
    priors = np.asarray(req["priors"], dtype=float)
    means = np.asarray(req["means"], dtype=float)
    covs = np.asarray(req["covariances"], dtype=float)
    inputs = np.asarray(req["inputs"], dtype=int)
    points = np.asarray(req["points"], dtype=float)
    gmm = GMM(n_components=len(priors), priors=priors, means=means, covariances=covs)
    pred = gmm.predict(inputs, points)
    outputs = [i for i in range(means.shape[1]) if i not in set(inputs.tolist())]
    json.dump({"outputs": outputs, "predictions": pred.tolist()}, sys.stdout)


if __name__ == "__main__":
    main()
