"""Debian's python3-cmaes on the seed's DMP problem through peglab's batches: learns or says how far it got."""
import sys

import numpy as np
from cmaes import CMA

import peglab

experiment = sys.argv[1] if len(sys.argv) > 1 else "experiments/seed_dmp.toml"
backend = sys.argv[2] if len(sys.argv) > 2 else "box2d"
problem = peglab.Problem(experiment, backend=backend)
optimizer = CMA(mean=problem.initial, sigma=0.1, seed=int(sys.argv[3]) if len(sys.argv) > 3 else 1)
for generation in range(1, 41):
    thetas = np.array([optimizer.ask() for _ in range(optimizer.population_size)])
    batch = problem.evaluate(thetas)  # noise-free rollouts, in parallel
    optimizer.tell(list(zip(thetas, batch["cost"])))
    if batch["success"].any():
        best = thetas[batch["success"]][0]
        print(f"learned at generation {generation} ({generation * len(thetas)} rollouts): "
              f"theta = {best}")
        break
else:
    print(f"not learned in 40 generations; best cost {batch['cost'].min():.6g}")
