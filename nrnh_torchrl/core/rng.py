"""Seeding and RNG state capture, so that a seed fixes a run and a checkpoint restores the streams."""

from __future__ import annotations

import logging
import random

import numpy as np
import torch


def seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)


def rng_state() -> dict:
    """Python's, NumPy's and torch's streams; a GPU learner's replay sampling and SAC draws also use the CUDA
    generators, which are kept once CUDA is in use."""
    state = {"python": random.getstate(), "numpy": np.random.get_state(), "torch": torch.get_rng_state()}
    if torch.cuda.is_available() and torch.cuda.is_initialized():
        state["cuda"] = torch.cuda.get_rng_state_all()
    return state


def set_rng_state(state: dict) -> None:
    random.setstate(state["python"])
    np.random.set_state(state["numpy"])
    torch.set_rng_state(state["torch"])
    cuda = state.get("cuda")
    if cuda is None or not torch.cuda.is_available():
        return
    if len(cuda) == torch.cuda.device_count():
        torch.cuda.set_rng_state_all(cuda)
    else:
        logging.getLogger(__name__).warning(
            "the checkpoint holds the random streams of %d CUDA devices and this machine has %d: the GPU streams "
            "start from the seed instead", len(cuda), torch.cuda.device_count())
