"""Older spelling of ``python -m nrnh_torchrl.studies.action_landscape``.

Kept so that ``python -m nrnh_torchrl.evaluation.action_landscape`` keeps working.
"""

if __name__ == "__main__":
    import runpy

    runpy.run_module("nrnh_torchrl.studies.action_landscape", run_name="__main__", alter_sys=True)
