"""Older spelling of ``python -m nrnh_torchrl.studies.policy_average``.

Kept so that ``python -m nrnh_torchrl.evaluation.policy_average`` keeps working.
"""

if __name__ == "__main__":
    import runpy

    runpy.run_module("nrnh_torchrl.studies.policy_average", run_name="__main__", alter_sys=True)
