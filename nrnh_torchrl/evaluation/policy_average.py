"""``python -m nrnh_torchrl.evaluation.policy_average``: another name for
``python -m nrnh_torchrl.studies.policy_average``, which it runs.
"""

if __name__ == "__main__":
    import runpy

    runpy.run_module("nrnh_torchrl.studies.policy_average", run_name="__main__", alter_sys=True)
