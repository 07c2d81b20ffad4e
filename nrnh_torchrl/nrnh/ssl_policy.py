"""SSL's real actions: drawn at random from the macro actions that avoid the collision (paper §2.3).

The safe set per collision case C_c is config (``pipeline.ssl.safe_actions``); the defaults turn towards a free
side ([0 1 0] → left or right, [0 1 1] → left, [1 1 0] → right, [1 1 1] → back) and drive forward when nothing
is ahead (C_c = 0). The chosen macro action is written as the continuous action at the centre of its bin, so the
car env (continuous mode) executes exactly that action and the actor learns on the same scale it outputs.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModuleBase

N_CASES = 5


def bin_centre(index: int, n: int) -> float:
    """The continuous action in [-1, 1] at the centre of macro action ``index`` of ``n``."""
    return -1.0 + (2.0 * index + 1.0) / n


class SafeRandomPolicy(TensorDictModuleBase):
    """Reads the collision case (``case_key``: the env's ground truth or CNN2's ``cnn2_case``), writes ``action``."""

    def __init__(self, safe_actions: Mapping[int | str, Sequence[str]], action_names: Sequence[str],
                 case_key: str = "collision_case", action_key: str = "action") -> None:
        super().__init__()
        names = list(action_names)
        table: list[list[float]] = []
        for case in range(N_CASES):
            allowed = safe_actions.get(case, safe_actions.get(str(case)))
            if not allowed:
                raise ValueError(f"safe_actions has no actions for collision case {case}; allowed keys: 0..4, each "
                                 f"a non-empty list of {names}")
            bad = [a for a in allowed if a not in names]
            if bad:
                raise ValueError(f"safe_actions[{case}] names unknown actions {bad}; allowed: {names}")
            table.append([bin_centre(names.index(a), len(names)) for a in allowed])
        self.table = table
        self.in_keys, self.out_keys = [case_key], [action_key]

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        case = tensordict.get(self.in_keys[0]).reshape(-1).long()
        values = []
        for c in case.tolist():
            options = self.table[c]
            values.append(options[int(torch.randint(len(options), ()).item())])
        action = torch.tensor(values, dtype=torch.float32).reshape(*tensordict.batch_size, 1)
        tensordict.set(self.out_keys[0], action)
        return tensordict
