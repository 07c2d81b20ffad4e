"""``python -m nrnh_torchrl.evaluation.algo_selection``: another name for
``python -m nrnh_torchrl.spherenav.algo_selection``, which it runs.
"""

if __name__ == "__main__":
    import runpy

    runpy.run_module("nrnh_torchrl.spherenav.algo_selection", run_name="__main__", alter_sys=True)
