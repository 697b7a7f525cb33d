"""Shared fixtures: the assets, the `autocage` executable, small meshes built here."""
import os
import subprocess

import numpy as np
import pytest

import autocage

ASSETS = os.environ.get("AUTOCAGE_ASSETS", os.path.join(os.path.dirname(__file__), "../../assets"))
EXE = os.environ.get("AUTOCAGE_EXE", "autocage")


def asset(name):
    return os.path.join(ASSETS, name)


def run_cli(*args):
    """Runs `autocage ARGS...`; returns (exit code, stdout, stderr)."""
    p = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def cube():
    """The unit cube [0, 1]^3: 8 vertices, 12 outward triangles."""
    V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    F = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    return V, F


@pytest.fixture(scope="session")
def hand():
    """assets/hand.off: 1197 vertices, 2390 faces."""
    return autocage.load(asset("hand.off"))


@pytest.fixture(scope="session")
def hand_cage(hand):
    """The hand's cage at 300 faces: (CV, CF, report)."""
    return autocage.generate(*hand, faces=300)
