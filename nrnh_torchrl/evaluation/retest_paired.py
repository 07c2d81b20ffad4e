"""Older spelling of ``python -m nrnh_torchrl.studies.retest_paired``.

Kept so that ``python -m nrnh_torchrl.evaluation.retest_paired`` keeps working.
"""

if __name__ == "__main__":
    import runpy

    runpy.run_module("nrnh_torchrl.studies.retest_paired", run_name="__main__", alter_sys=True)
