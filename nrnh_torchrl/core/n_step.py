"""n-step returns for the replay buffer (``algo.n_step``; not in the thesis, which bootstraps after one step).

A transition stored from frame t carries the discounted sum of the next n rewards, r_t + γ r_{t+1} + … +
γ^{n-1} r_{t+n-1}, the observation after frame t+n-1, and ``steps_to_next_obs`` = n. The TD target then
bootstraps with γ^steps: torchrl's TD(0) estimator reads that key, and so do the fast losses. A window that an
episode end cuts short stops there (fewer steps); it keeps the episode's ``terminated`` flag, so a terminal
transition does not bootstrap and a time-limit cut does, as the 1-step targets do.

The collector hands over consecutive frames of one env, split into batches; the last n-1 frames of a batch
wait for the next one (:meth:`NStepReturns.flush` emits them with the window they have, e.g. when a collector
restarts and the env is reset without an episode end). The targets use the behaviour policy's actions for the
n-1 later steps, without an off-policy correction: the usual bias of n-step DDPG/TD3/SAC variants.
"""

from __future__ import annotations

import torch
from tensordict import TensorDictBase

STEPS_KEY = "steps_to_next_obs"  # torchrl's ``tensor_keys.steps_to_next_obs`` default
NEXT_KEYS = (("next", "observation"), ("next", "done"), ("next", "terminated"))


class NStepReturns:
    """Turns a stream of consecutive 1-step transitions into n-step ones, holding back those whose window is open."""

    def __init__(self, n: int, gamma: float) -> None:
        if not isinstance(n, int) or isinstance(n, bool) or n < 1:
            raise ValueError(f"n_step={n!r} is invalid; expected an integer >= 1")
        self.n = n
        self.gamma = float(gamma)
        self._pending: TensorDictBase | None = None

    def __call__(self, batch: TensorDictBase) -> TensorDictBase:
        """The n-step transitions whose window closed in ``batch`` (one env's frames in order, batch shape [T])."""
        if batch.ndim != 1:
            raise ValueError("n-step returns need one env's frames in order (batch shape [T]); "
                             f"got {list(batch.shape)}")
        if self._pending is not None:
            batch = torch.cat([self._pending, batch], 0)
            self._pending = None
        return self._emit(batch, final=False)

    def flush(self) -> TensorDictBase | None:
        """The held-back transitions, each with the window it has (the stream is cut here)."""
        pending, self._pending = self._pending, None
        return None if pending is None else self._emit(pending, final=True)

    @property
    def pending(self) -> TensorDictBase | None:
        """The held-back 1-step frames: a checkpoint saves them with the replay buffer, and setting them from one
        makes the next call or :meth:`flush` emit them first."""
        return self._pending

    @pending.setter
    def pending(self, frames: TensorDictBase | None) -> None:
        self._pending = frames

    def _emit(self, stream: TensorDictBase, final: bool) -> TensorDictBase:
        length = stream.shape[0]
        done = stream.get(("next", "done")).reshape(length)
        idx = torch.arange(length)
        # first episode end at or after each frame (``length`` if none in the stream)
        ends = torch.where(done, idx, torch.full_like(idx, length))
        first_end = ends.flip(0).cummin(0).values.flip(0)
        last = torch.minimum(idx + self.n - 1, first_end)
        if final:
            last = last.clamp(max=length - 1)
        closed = last < length
        if not bool(closed.all()):  # the open windows are a suffix: hold those frames for the next batch
            self._pending = stream[~closed].clone()
        if self.n == 1:
            return stream[closed]
        rows, last = idx[closed], last[closed]
        reward = stream.get(("next", "reward"))
        total = torch.zeros_like(reward[rows])
        for k in range(self.n):
            at = rows + k
            live = (at <= last).reshape(-1, *([1] * (reward.ndim - 1)))
            total = total + torch.where(live, reward[at.clamp(max=length - 1)] * self.gamma**k, 0.0)
        out = stream[rows].clone()
        out.set(("next", "reward"), total)
        for key in NEXT_KEYS:
            out.set(key, stream.get(key)[last])
        out.set(STEPS_KEY, (last - rows + 1).to(reward.dtype).reshape(total.shape))
        return out
