"""Hearth in-process: the household simulator and ALFRED-style benchmark of the `hearth` binary,
called from Python with no server, X display or GPU.

- `hearth.thor.Controller`: AI2-THOR's `Controller` (as ALFRED's `env/thor_env.py` uses it).
- `hearth.gym.AlfredEnv` / `AlfredVectorEnv`: gymnasium environments over `hearth gen` datasets
  (`pip install "./python[gym]"`).
- `hearth.Simulator`, `hearth.Dataset`: the native classes both are built on.
"""

from ._hearth import Dataset, Simulator, __version__, bundled_scene_names, step_batch

__all__ = [
    "Dataset",
    "Simulator",
    "__version__",
    "bundled_scene_names",
    "step_batch",
]
