"""Hearth in-process: the household simulator and ALFRED-style benchmark of the `hearth` binary,
called from Python with no server, X display or GPU.

- `hearth.thor.Controller`: AI2-THOR's `Controller` (as ALFRED's `env/thor_env.py` uses it).
- `hearth.gym.AlfredEnv` / `AlfredVectorEnv`: gymnasium environments over `hearth gen` datasets
  (`pip install "./python[gym]"`).
- `hearth.gen(...)`, `hearth.eval(agent, ...)`: the benchmark as the command line runs it, for
  any Python agent with `reset(episode)` and `act(observation)`.
- `hearth.Simulator`, `hearth.Dataset`: the native classes all of it is built on.
"""

import os as _os
import tempfile as _tempfile

# Mesa's drivers look for a display and complain when XDG_RUNTIME_DIR is unset, as on headless
# machines; Hearth renders off-screen, so point it at the temporary folder (as the binary does).
_os.environ.setdefault("XDG_RUNTIME_DIR", _tempfile.gettempdir())

from ._hearth import (  # noqa: E402
    Dataset,
    Simulator,
    __version__,
    bundled_scene_names,
    bundled_scenes_dir,
    step_batch,
)
from .benchmark import eval, gen  # noqa: A004, E402 - hearth.eval is the benchmark's verb

__all__ = [
    "Dataset",
    "eval",
    "gen",
    "Simulator",
    "__version__",
    "bundled_scene_names",
    "bundled_scenes_dir",
    "step_batch",
]
