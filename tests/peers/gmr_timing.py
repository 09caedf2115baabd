#!/usr/bin/env python3
"""Per-query time of the `gmr` package (gmr==2.0.3) for GMR with K components,
2-D input -> 2-D output, on a random GMM (the cost does not depend on values).
Prints JSON: single-query and batched per-point times in microseconds."""
import json
import sys
import time

import numpy as np
from gmr import GMM


def random_gmm(k, d, rng):
    priors = rng.uniform(0.2, 1.0, k)
    priors /= priors.sum()
    means = rng.uniform(-5, 5, (k, d))
    covs = []
    for _ in range(k):
        m = rng.uniform(-1, 1, (d, d))
        covs.append(m @ m.T + 0.2 * np.eye(d))
    return GMM(n_components=k, priors=priors, means=means, covariances=np.array(covs))


def main():
    k = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    rng = np.random.default_rng(1)
    gmm = random_gmm(k, 4, rng)
    idx = np.array([0, 1])
    x = rng.uniform(-3, 3, (1, 2))
    reps = 2000
    gmm.predict(idx, x)
    t0 = time.perf_counter()
    for _ in range(reps):
        gmm.predict(idx, x)
    single = (time.perf_counter() - t0) / reps * 1e6
    xb = rng.uniform(-3, 3, (100000, 2))
    t0 = time.perf_counter()
    gmm.predict(idx, xb)
    batch = (time.perf_counter() - t0) / len(xb) * 1e6
    json.dump({"k": k, "single_query_us": single, "batched_per_point_us": batch}, sys.stdout)
    print()


if __name__ == "__main__":
    main()
