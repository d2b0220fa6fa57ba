"""peglab from Python: planar contact tasks, policies and learners on Box2D, Bullet and
MuJoCo, through the same C++ as the `peglab` command line.

    import peglab
    peglab.tasks()                                  # the catalog, with parameters
    r = peglab.rollout("peg_insertion", backend="mujoco", policy="pd")
    r["states"].shape                               # (T + 1, 6), as `peglab rollout` writes
    problem = peglab.Problem("experiments/seed_dmp.toml")
    problem.evaluate(thetas)["cost"]                # a batch of parameter vectors, in parallel

Errors: bad input raises ValueError with the CLI's message, a failed run RuntimeError.
See docs/python.md for the whole interface and peglab.gym for the Gymnasium contract.
"""

from ._peglab import (  # noqa: F401 (the public interface)
    Batch,
    Episode,
    Learner,
    Problem,
    World,
    __version__,
    backends,
    learners,
    load_plugin,
    policies,
    rollout,
    tasks,
)

__all__ = [
    "Batch", "Episode", "Learner", "Problem", "World", "__version__", "backends", "learners",
    "load_plugin", "policies", "rollout", "tasks", "built_backends",
]


def built_backends():
    """Names of the backends built into this peglab."""
    return [b["name"] for b in backends() if b["built"]]
