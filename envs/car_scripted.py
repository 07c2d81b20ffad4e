"""Older spelling of ``python -m envs.car.scripted``, kept so that ``python -m envs.car_scripted`` works."""

if __name__ == "__main__":
    import runpy

    runpy.run_module("envs.car.scripted", run_name="__main__", alter_sys=True)
