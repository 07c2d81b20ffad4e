"""``python -m nrnh_torchrl.evaluation.action_landscape``: another name for
``python -m nrnh_torchrl.studies.action_landscape``, which it runs.
"""

if __name__ == "__main__":
    import runpy

    runpy.run_module("nrnh_torchrl.studies.action_landscape", run_name="__main__", alter_sys=True)
