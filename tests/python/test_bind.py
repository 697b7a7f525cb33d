"""bind() and deform(): the cage's coordinates move the model as the cage moves."""
import numpy as np

import autocage
from conftest import cube, run_cli


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


AFFINE = np.array([[1.2, 0.3, -0.1], [0.05, 0.8, 0.2], [-0.2, 0.1, 1.4]])
SHIFT = np.array([0.4, -1.0, 0.25])


def test_mvc_reproduces_affine_maps(hand, hand_cage):
    V, _ = hand
    CV, CF, _ = hand_cage
    binding = autocage.bind(V, CV, CF)
    assert binding.coords == "mvc" and binding.points == len(V)
    diagonal = np.linalg.norm(V.max(axis=0) - V.min(axis=0))
    assert np.abs(binding.deform(CV) - V).max() < 1e-12 * diagonal
    moved = binding.deform(CV @ AFFINE.T + SHIFT)
    assert np.abs(moved - (V @ AFFINE.T + SHIFT)).max() < 1e-9 * diagonal


def test_green_reproduces_similarities(hand, hand_cage):
    V, _ = hand
    CV, CF, _ = hand_cage
    binding = autocage.bind(V, CV, CF, coords="green")
    assert binding.coords == "green"
    S = 1.7 * rotation([1, 2, 0.5], 0.8)
    moved = binding.deform(CV @ S.T + SHIFT)
    diagonal = np.linalg.norm(V.max(axis=0) - V.min(axis=0))
    assert np.abs(moved - (V @ S.T + SHIFT)).max() < 1e-6 * diagonal


def test_moving_one_cage_vertex_moves_the_points_near_it():
    V, F = cube()
    points = np.array([[0.9, 0.9, 0.9], [0.1, 0.1, 0.1], [0.5, 0.5, 0.5]])
    binding = autocage.bind(points, V, F)
    moved = V.copy()
    moved[7] += [0.5, 0.5, 0.5]  # the corner (1, 1, 1)
    d = binding.deform(moved) - points
    assert (d[0] > 0).all() and (d[0] > 2 * d[2]).all() and (d[2] > 2 * d[1]).all()
    assert np.abs(d[1]).max() < 0.05


def test_deform_is_the_command_lines(tmp_path, hand, hand_cage):
    CV, CF, _ = hand_cage
    moved = CV.copy()
    moved[:10] += 0.05
    autocage.save(tmp_path / "model.obj", *hand)
    autocage.save(tmp_path / "cage.obj", CV, CF)
    autocage.save(tmp_path / "moved.obj", moved, CF)
    for coords in ("mvc", "green"):
        code, _, err = run_cli("deform", tmp_path / "model.obj", tmp_path / "cage.obj",
                               tmp_path / "moved.obj", "-o", tmp_path / "out.obj",
                               "--coords", coords)
        assert code == 0, err
        out, _ = autocage.load(tmp_path / "out.obj")
        assert np.array_equal(autocage.bind(hand[0], CV, CF, coords=coords).deform(moved), out)


def test_binding_keeps_its_rest_cage():
    V, F = cube()
    CV, CF = autocage.bind(V * 0.5 + 0.25, V, F).cage
    assert np.array_equal(CV, V) and np.array_equal(CF, F)


def test_save_and_load_give_back_the_arrays(tmp_path, hand):
    V, F = hand
    jittered = V + 1e-7 * np.sin(np.arange(V.size)).reshape(V.shape)
    for name in ("mesh.obj", "mesh.off"):
        autocage.save(tmp_path / name, jittered, F)
        V2, F2 = autocage.load(str(tmp_path / name))
        assert np.array_equal(V2, jittered) and np.array_equal(F2, F)
