"""The error for an env keyword argument that the env does not know."""

from __future__ import annotations

from collections.abc import Sequence


class UnknownArgument(TypeError, ValueError):
    """An unknown keyword argument: a ``TypeError`` worded as Python words one, so that clients which pass optional
    arguments and retry without them on that error (TorchRL's ``GymEnv`` passes ``frameskip``) work, and a
    ``ValueError`` like every other bad parameter of these envs."""

    def __init__(self, message: str, names: Sequence[str] = ()) -> None:
        # one positional message too: gymnasium re-raises an env creator's error as type(error)(message)
        super().__init__(f"{message} (unexpected keyword argument {names[0]!r})" if names else message)
