"""Bad arrays, options and files raise ValueError (OSError for a file that cannot be written)
with the message the command line prints for the same problem in a file."""
import re

import numpy as np
import pytest

import autocage
from conftest import asset, cube, run_cli

V4 = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
F4 = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])


def with_value(A, row, col, value, dtype=None):
    A = A.astype(dtype or A.dtype)
    A[row, col] = value
    return A


def off_text(V, F):
    lines = ["OFF", f"{len(V)} {len(F)} 0"]
    lines += [" ".join(str(x) for x in v) for v in V]
    lines += [" ".join(str(i) for i in [len(f), *f]) for f in F]
    return "\n".join(lines) + "\n"


def cli_error(tmp_path, text, *flags):
    """What `autocage generate` says about a file holding `text`, less "error: FILE: " and the
    line."""
    path = tmp_path / "model.off"
    path.write_text(text)
    code, _, err = run_cli("generate", path, "-o", tmp_path / "cage.obj", *flags)
    assert code == 2
    line = err.strip().splitlines()[-1]
    return re.sub(r" \(line \d+\)$", "", line.removeprefix(f"error: {path}: "))


def module_error(call):
    with pytest.raises(ValueError) as e:
        call()
    return str(e.value)


def problem(message, name):
    """The message less the array's name and its row."""
    return re.sub(r" \(row \d+\)$", "", message.removeprefix(name + ": "))


# (what, V, F, expected message): each also written to an OFF file for the command line.
ARRAY_CASES = [
    ("nan", with_value(V4, 2, 1, np.nan), F4, "V: coordinate 'nan' is not finite (row 2)"),
    ("inf", with_value(V4, 3, 0, -np.inf), F4, "V: coordinate '-inf' is not finite (row 3)"),
    ("index out of range", V4, with_value(F4, 1, 2, 7),
     "F: vertex index '7' out of range [0, 4) (row 1)"),
    ("negative index", V4, with_value(F4, 0, 0, -1), "F: vertex index '-1' out of range [0, 4) (row 0)"),
    ("no faces", V4, np.zeros((0, 3), int), "F: no faces (4 vertices only)"),
    ("no vertices and no faces", np.zeros((0, 3)), np.zeros((0, 3), int),
     "V, F: no vertices and no faces"),
    ("degenerate", V4[[0, 0, 0]], np.array([[0, 1, 2]]), "F: all 1 faces are degenerate (zero area)"),
]


@pytest.mark.parametrize("what, V, F, expected", ARRAY_CASES, ids=[c[0] for c in ARRAY_CASES])
def test_bad_arrays_as_bad_files(tmp_path, what, V, F, expected):
    message = module_error(lambda: autocage.generate(V, F))
    assert message == expected
    # The same problem in a file: the command line's message, the file's name for the array's.
    assert problem(message, message.split(": ")[0]) == cli_error(tmp_path, off_text(V, F))


def test_short_row_as_in_a_file(tmp_path):
    message = module_error(lambda: autocage.generate(V4[:, :2], F4))
    assert message == "V: vertex needs 3 coordinates, found 2 (row 0)"
    text = off_text(V4, F4).replace("0.0 0.0 0.0\n", "0.0 0.0\n", 1)
    assert problem(message, "V") == cli_error(tmp_path, text)


@pytest.mark.parametrize("V, F, expected", [
    (V4.ravel(), F4, "V: expected a #V x 3 array of positions, got shape (12,)"),
    (V4[None], F4, "V: expected a #V x 3 array of positions, got shape (1, 4, 3)"),
    (V4.astype(str), F4, "V: coordinates must be real numbers, got dtype <U32"),
    (V4.astype(complex), F4, "V: coordinates must be real numbers, got dtype complex128"),
    (V4, F4.astype(float), "F: vertex indices must be integers, got dtype float64"),
    (V4, F4.ravel(), "F: expected a #F x 3 array of vertex indices, got shape (12,)"),
    (V4, F4[:, :2], "F: face with 2 vertices (at least 3 needed) (row 0)"),
    (V4, np.hstack([F4, F4[:, :1]]), "F: face with 4 vertices (the arrays hold triangles only) (row 0)"),
    (V4, F4.astype(np.uint64) - np.uint64(1),
     "F: vertex index '18446744073709551615' out of range [0, 4) (row 0)"),
])
def test_bad_array_shapes_and_types(V, F, expected):
    assert module_error(lambda: autocage.generate(V, F)) == expected


def test_lists_are_arrays():
    # Nested lists convert like arrays; a ragged one is refused with NumPy's reason.
    CV, CF, _ = autocage.generate(cube()[0].tolist(), cube()[1].tolist(), faces=0, max_iter=5,
                                   validate=False)
    assert len(CF) > 0
    message = module_error(lambda: autocage.generate([[0, 0, 0], [1, 0]], F4))
    assert message.startswith("V: not an array (")


# Options: the option table's message, which the command line prints for the same flag.
@pytest.mark.parametrize("options, flags", [
    ({"faces": -3}, ["--faces", "-3"]),
    ({"faces": "many"}, ["--faces", "many"]),
    ({"shell_cell": 3.0}, ["--shell-cell", "3.0"]),
    ({"split": "w,q"}, ["--split", "w,q"]),
    ({"net": "cloud"}, ["--net", "cloud"]),
    ({"remesh": "maybe"}, ["--remesh", "maybe"]),
    ({"step": 0.001, "min_step": 0.01}, ["--step", "0.001", "--min-step", "0.01"]),
    ({"attraction": float("nan")}, ["--attraction", "nan"]),
])
def test_bad_options_as_on_the_command_line(tmp_path, hand, options, flags):
    message = module_error(lambda: autocage.generate(*hand, **options))
    code, _, err = run_cli("generate", asset("hand.off"), "-o", tmp_path / "cage.obj", *flags)
    assert code == 2
    assert err.strip().splitlines()[-1] == "error: " + message


@pytest.mark.parametrize("options, expected", [
    ({"frobnicate": 3}, "unknown option 'frobnicate' (options: bv, split, clearance, faces, net, "),
    ({"faces": object()}, "faces: expected a number, a string or a boolean"),
    ({"shell_cell": 0.02, "shell-cell": 0.03}, "shell-cell: given twice (as shell_cell and shell-cell)"),
    ({"remesh": 2.5}, "remesh: '2.5' is not on/off"),
])
def test_bad_options(options, expected):
    assert module_error(lambda: autocage.generate(V4, F4, **options)).startswith(expected)


def test_check_errors(tmp_path, hand):
    V, F = hand
    message = module_error(lambda: autocage.check(V, F, V, F, clearance=3))
    assert message == "clearance: 3 is out of range (allowed: [0, 1])"
    code, _, err = run_cli("check", asset("hand.off"), asset("hand.off"), "--clearance", "3")
    assert code == 2 and err.strip() == "error: --" + message
    assert module_error(lambda: autocage.check(V, F, V, F, samples=-1)).startswith(
        "samples: -1 is out of range")
    assert module_error(lambda: autocage.check(V, F, with_value(V, 5, 0, np.nan), F)) == \
        "CV: coordinate 'nan' is not finite (row 5)"
    assert module_error(lambda: autocage.check(V, F, V, F[:0])) == \
        f"CF: no faces ({len(V)} vertices only)"


def test_bind_errors():
    V, F = cube()
    inside = V * 0.5 + 0.25
    assert module_error(lambda: autocage.bind(inside, V, F, coords="harmonic")) == \
        "coords: expected mvc or green, got 'harmonic'"
    # The cage must be closed: the core's message.
    assert module_error(lambda: autocage.bind(inside, V, F[1:])).startswith("cage: ")
    assert module_error(lambda: autocage.bind(inside[:0], V, F)) == "V: no vertices"
    binding = autocage.bind(inside, V, F)
    assert module_error(lambda: binding.deform(V[1:])) == \
        "the deformed cage has 7 vertices but the cage the model was bound to has 8"
    assert module_error(lambda: binding.deform(with_value(V, 0, 2, np.inf))) == \
        "CV2: coordinate 'inf' is not finite (row 0)"


def test_file_errors(tmp_path):
    missing = tmp_path / "missing.obj"
    assert module_error(lambda: autocage.load(missing)) == f"{missing}: file does not exist"
    bad = tmp_path / "bad.off"
    bad.write_text(off_text(V4, with_value(F4, 1, 2, 7)))
    message = module_error(lambda: autocage.load(bad))
    code, _, err = run_cli("generate", bad, "-o", tmp_path / "cage.obj")
    assert code == 2 and err.strip() == "error: " + message
    V, F = cube()
    assert "extension" in module_error(lambda: autocage.save(tmp_path / "cube.xyz", V, F))
    with pytest.raises(OSError, match="no/such/dir"):
        autocage.save(tmp_path / "no/such/dir/cube.obj", V, F)
    assert not (tmp_path / "cube.xyz").exists()
