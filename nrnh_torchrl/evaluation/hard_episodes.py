"""``python -m nrnh_torchrl.evaluation.hard_episodes``: another name for
``python -m nrnh_torchrl.studies.hard_episodes``, which it runs.
"""

if __name__ == "__main__":
    import runpy

    runpy.run_module("nrnh_torchrl.studies.hard_episodes", run_name="__main__", alter_sys=True)
