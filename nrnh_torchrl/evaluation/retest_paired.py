"""``python -m nrnh_torchrl.evaluation.retest_paired``: another name for
``python -m nrnh_torchrl.studies.retest_paired``, which it runs.
"""

if __name__ == "__main__":
    import runpy

    runpy.run_module("nrnh_torchrl.studies.retest_paired", run_name="__main__", alter_sys=True)
