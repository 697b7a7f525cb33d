"""Automatic cage generation (Kanaya et al.): a coarse closed triangle mesh around a dense model,
and cage coordinates that move the model with it. Meshes are NumPy arrays: V #V x 3 float64
positions, F #F x 3 int vertex indices (counter-clockwise seen from outside).

generate(V, F, faces=..., **options) -> (CV, CF, report)   as `autocage generate`
generate(V, F, faces=[1000, 300, 100]) -> [(CV, CF, report), ...]  nested cages, finest first
check(V, F, CV, CF, clearance=...) -> dict                  as `autocage check --json`
bind(V, CV, CF, coords="mvc"|"green").deform(CV2) -> moved  as `autocage deform`
load(path) -> (V, F); save(path, V, F); option_list()
"""
import os

# OpenMP threads that spin while they wait for work take the cores from the thread that has work
# (the command line runs with passive waiting for that reason, see src/cli/main.cpp), and so does
# the module unless the caller chose otherwise. The OpenMP runtime reads this when it loads, that
# is with the extension below unless the process loaded it before (Blender does).
os.environ.setdefault("OMP_WAIT_POLICY", "passive")

from ._autocage import (Binding, CageError, __version__, bind, check, generate, load,  # noqa: E402
                        option_list, save)

__all__ = ["Binding", "CageError", "bind", "check", "generate", "load", "option_list", "save"]
