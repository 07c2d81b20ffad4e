"""The training loop's uniform sampler draws the same batches as ``replay.sample()`` on the same seed."""

from __future__ import annotations

import torch
from tensordict import TensorDict
from torchrl.data import LazyTensorStorage, ListStorage, TensorDictReplayBuffer

from nrnh_torchrl.core.offpolicy import make_replay, uniform_sampler


def _data(n: int) -> TensorDict:
    return TensorDict({"observation": torch.randn(n, 3), "action": torch.randn(n, 2),
                       "next": {"reward": torch.randn(n, 1), "done": torch.zeros(n, 1, dtype=torch.bool)}}, [n])


def test_same_batches_as_replay_sample():
    replay = make_replay({"buffer_size": 100, "batch_size": 8})
    replay.extend(_data(30))
    sample = uniform_sampler(replay)
    for seed in range(3):
        torch.manual_seed(seed)
        ref = replay.sample()
        torch.manual_seed(seed)
        ours = sample()
        assert set(ours.keys(True, True)) == set(ref.keys(True, True))
        assert (ours == ref).all()
    replay.extend(_data(200))  # wraps around: indices now span the whole (full) storage
    torch.manual_seed(9)
    ref = replay.sample()
    torch.manual_seed(9)
    assert (sample() == ref).all()


def test_other_buffers_use_their_own_sample():
    replay = TensorDictReplayBuffer(storage=ListStorage(10), batch_size=2)
    assert uniform_sampler(replay) == replay.sample
    plain = make_replay({"buffer_size": 10, "batch_size": 2})
    assert uniform_sampler(plain) != plain.sample
    assert isinstance(plain._storage, LazyTensorStorage)
