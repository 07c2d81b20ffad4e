"""Older spelling of ``python -m nrnh_torchrl.studies.hard_episodes``.

Kept so that ``python -m nrnh_torchrl.evaluation.hard_episodes`` keeps working.
"""

if __name__ == "__main__":
    import runpy

    runpy.run_module("nrnh_torchrl.studies.hard_episodes", run_name="__main__", alter_sys=True)
