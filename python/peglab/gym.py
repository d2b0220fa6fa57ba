"""peglab tasks as Gymnasium environments.

    from peglab.gym import PeglabEnv
    env = PeglabEnv("peg_insertion", backend="box2d")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

The contract (Gymnasium's Env API): reset(seed=None, options=None) -> (obs, info);
step(action) -> (obs, reward, terminated, truncated, info); action_space and
observation_space are boxes; render() draws the scene. The class subclasses gymnasium.Env
when gymnasium can be imported and keeps the same contract when it cannot (Debian 12
does not package gymnasium).

- observation: the task's observation (by default the actuated body's x, y, theta, vx,
  vy, omega), float64, inside the task's divergence bounds;
- action: the wrench (fx, fy, torque) on the actuated body, held for one control period;
- reward: minus the task's state cost at the new step (its declared Task::state_cost, or
  the seed's eq. 2-3 term ||s - g||^2);
- terminated: the divergence guard stopped the episode (info["diverged"]);
- truncated: the task's horizon was reached; info["success"] then says whether the
  task's success test passed.
The physics is deterministic: reset's seed seeds only action_space.sample().
"""

import numpy as np

from . import _peglab

try:  # pragma: no cover - depends on what is installed
    import gymnasium as _gymnasium

    _Base = _gymnasium.Env
    _Box = _gymnasium.spaces.Box
except ImportError:  # the same contract without gymnasium
    _gymnasium = None
    _Base = object
    _Box = None


class Box:
    """A box space, the subset of gymnasium.spaces.Box that peglab's environments use."""

    def __init__(self, low, high, shape, dtype=np.float64, seed=None):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """Uniform where both bounds are finite, else a standard normal draw (clipped)."""
        finite = np.isfinite(self.low) & np.isfinite(self.high)
        out = self.np_random.standard_normal(self.shape)
        uniform = self.np_random.uniform(np.where(finite, self.low, 0.0),
                                         np.where(finite, self.high, 1.0))
        out = np.where(finite, uniform, out)
        return np.clip(out, self.low, self.high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


def _box(low, high, shape):
    if _Box is not None:
        return _Box(low=np.asarray(low, dtype=np.float64), high=np.asarray(high, dtype=np.float64),
                    shape=shape, dtype=np.float64)
    return Box(low, high, shape)


class PeglabEnv(_Base):
    """One peglab task on one backend as a Gymnasium environment."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, task="peg_insertion", backend="box2d", sets=None, render_mode=None,
                 max_action=np.inf):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if not isinstance(task, str) or not isinstance(backend, str):
            raise TypeError("task and backend are names (str)")
        self._episode = _peglab.Episode(task, backend, dict(sets or {}))
        self.task, self.backend, self.render_mode = task, backend, render_mode
        position, angle, speed = self._episode.bounds
        bound = np.array([position, position, angle, speed, speed, speed])
        self.observation_space = _box(-bound, bound, (6,))
        self.action_space = _box(-max_action, max_action, (3,))
        self._scene = self._episode.scene()
        self._last = None
        self._done = True

    def reset(self, seed=None, options=None):
        if _gymnasium is not None:
            super().reset(seed=seed)
        if seed is not None:
            self.action_space.seed(seed)
        obs = np.asarray(self._episode.reset(), dtype=np.float64)
        self._done = False
        self._last = obs
        return obs, {"step": 0, "time": 0.0}

    def step(self, action):
        if self._done:
            raise RuntimeError("step() after the episode ended: call reset()")
        action = np.asarray(action, dtype=np.float64)
        if action.shape != (3,):
            raise ValueError(f"an action is (fx, fy, torque): shape (3,), got {action.shape}")
        obs, cost, diverged, ended = self._episode.step(action)
        obs = np.asarray(obs, dtype=np.float64)
        steps = self._episode.steps
        terminated = bool(diverged)
        truncated = bool(ended and not diverged)
        self._done = bool(ended)
        self._last = obs
        info = {"step": steps, "time": steps * self._episode.control_period,
                "diverged": bool(diverged), "cost": float(cost)}
        if truncated:
            info["success"] = bool(self._episode.success())
        return obs, -float(cost), terminated, truncated, info

    def trajectory(self):
        """The episode so far as peglab.rollout returns it (arrays of every step)."""
        return self._episode.trajectory()

    def render(self):
        """An RGB image (H, W, 3) of the scene: fixed bodies grey, the recorded bodies blue."""
        if self.render_mode != "rgb_array":
            return None
        return _draw(self._scene, self._episode.trajectory(), self._episode.recorded_bodies)

    def close(self):
        pass


def _draw(scene, trajectory, recorded, size=(240, 320)):
    """A small rasteriser: boxes as filled polygons on a white canvas (numpy only)."""
    t = trajectory["steps"]
    poses = {name: trajectory["bodies"][t, i, :3] for i, name in enumerate(recorded)}
    boxes = []
    for body in scene:
        x, y, th = poses.get(body["name"], (body["x"], body["y"], body["theta"]))
        boxes.append((x, y, th, body["half_width"], body["half_height"], body["fixed"]))
    xs = [b[0] for b in boxes]
    ys = [b[1] for b in boxes]
    cx, cy = np.mean(xs), np.mean(ys)
    span = max(max(abs(b[0] - cx) + max(b[3], b[4]) for b in boxes),
               max(abs(b[1] - cy) + max(b[3], b[4]) for b in boxes), 1e-3) * 1.1
    h, w = size
    scale = min(h, w) / (2 * span)
    gy, gx = np.mgrid[0:h, 0:w]
    px = cx + (gx - w / 2) / scale
    py = cy - (gy - h / 2) / scale
    image = np.full((h, w, 3), 255, dtype=np.uint8)
    for x, y, th, hw, hh, fixed in boxes:
        c, s = np.cos(th), np.sin(th)
        lx = c * (px - x) + s * (py - y)
        ly = -s * (px - x) + c * (py - y)
        inside = (np.abs(lx) <= hw) & (np.abs(ly) <= hh)
        image[inside] = (160, 160, 160) if fixed else (40, 90, 200)
    return image
