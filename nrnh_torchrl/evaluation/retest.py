"""``python -m nrnh_torchrl.evaluation.retest``: another name for
``python -m nrnh_torchrl.studies.retest``, which it runs.
"""

if __name__ == "__main__":
    import runpy

    runpy.run_module("nrnh_torchrl.studies.retest", run_name="__main__", alter_sys=True)
