"""``python -m envs.car_scripted``: another name for ``python -m envs.car.scripted``, which it runs."""

if __name__ == "__main__":
    import runpy

    runpy.run_module("envs.car.scripted", run_name="__main__", alter_sys=True)
