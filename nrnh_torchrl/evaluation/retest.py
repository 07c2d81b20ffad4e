"""Older spelling of ``python -m nrnh_torchrl.studies.retest``.

Kept so that ``python -m nrnh_torchrl.evaluation.retest`` keeps working.
"""

if __name__ == "__main__":
    import runpy

    runpy.run_module("nrnh_torchrl.studies.retest", run_name="__main__", alter_sys=True)
