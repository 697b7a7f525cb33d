"""generate() makes the command line's cage and report; check() its check."""
import json
import threading
import time

import numpy as np
import pytest

import autocage
from conftest import asset, cube, run_cli

CHECK_NAMES = ["closed", "manifold", "oriented", "no_self_intersection", "no_contact",
               "vertices_inside", "samples_inside"]


def without_times(report):
    """The report with its wall-clock figures (every "...seconds", "time") taken out."""
    if isinstance(report, dict):
        return {k: without_times(v) for k, v in report.items()
                if not k.endswith("seconds") and k != "time"}
    if isinstance(report, list):
        return [without_times(v) for v in report]
    return report


def cli_flags(options):
    flags = []
    for name, value in options.items():
        flags += ["--" + name.replace("_", "-"), str(value)]
    return flags


@pytest.mark.parametrize("model, options, measure", [
    ("hand.off", {"faces": 300}, False),
    ("bunny.obj", {"faces": 200, "shell_cell": 0.03, "clearance": 0.005}, True),
    ("hand.off", {"net": "hull", "max_iter": 60}, False),
])
def test_cage_is_the_command_lines(tmp_path, model, options, measure):
    V, F = autocage.load(asset(model))
    CV, CF, report = autocage.generate(V, F, measure=measure, **options)

    cage, report_path = tmp_path / "cage.obj", tmp_path / "report.json"
    code, _, err = run_cli("generate", asset(model), "-o", cage, "--report", report_path,
                           *cli_flags(options), *(["--measure"] if measure else []))
    assert code == 0, err
    cli_V, cli_F = autocage.load(cage)
    assert CV.dtype == np.float64 and CF.dtype == np.int32
    assert np.array_equal(CV, cli_V) and np.array_equal(CF, cli_F)
    assert without_times(report) == without_times(json.loads(report_path.read_text()))
    assert (report["check"]["measures"]["hausdorff_cage_to_model"] is not None) == measure


def test_report_holds_the_check(hand, hand_cage):
    V, F = hand
    CV, CF, report = hand_cage
    assert report["model"]["vertices"] == len(V) and report["model"]["faces"] == len(F)
    assert report["parameters"]["faces"] == 300
    assert report["stages"][-1]["name"] == "cage"
    assert report["stages"][-1]["faces"] == len(CF) <= 300
    check = report["check"]
    assert check["valid"] is True and check["reason"] is None
    assert [c["name"] for c in check["checks"]] == CHECK_NAMES
    assert all(c["status"] == "passed" for c in check["checks"])
    assert check["measures"]["faces"] == len(CF) and check["measures"]["vertices"] == len(CV)
    # Without measure=True the distances are not measured (generate's default, as --measure).
    assert check["measures"]["hausdorff_cage_to_model"] is None


def test_options_by_either_name_and_without_check(hand):
    V, F = hand
    a = autocage.generate(V, F, faces=120, shell_cell=0.03, validate=False)
    b = autocage.generate(V, F, **{"faces": 120, "shell-cell": 0.03}, validate=False)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert "check" not in a[2]
    assert a[2]["parameters"]["shell-cell"] == 0.03


def test_check_fields(hand, hand_cage):
    V, F = hand
    CV, CF, _ = hand_cage
    check = autocage.check(V, F, CV, CF)
    assert check["valid"] is True and check["reason"] is None
    assert [c["name"] for c in check["checks"]] == CHECK_NAMES
    assert all(n == 0 for k, n in check["counts"].items() if k != "samples")
    assert check["counts"]["samples"] == 4096
    m = check["measures"]
    assert m["faces"] == len(CF) and m["vertices"] == len(CV)
    assert m["face_ratio"] == pytest.approx(len(CF) / len(F))
    assert 0 < m["hull_volume_ratio"] and m["volume_ratio"] > 1
    assert 0 < m["hausdorff_model_to_cage"] and 0 < m["mean_distance_cage_to_model"] <= \
        m["hausdorff_cage_to_model"]
    assert 0 < m["min_distance"] and 0 < m["min_angle_deg"] < 60


def test_check_is_the_command_lines(tmp_path, hand, hand_cage):
    CV, CF, _ = hand_cage
    autocage.save(tmp_path / "cage.off", CV, CF)
    code, out, err = run_cli("check", asset("hand.off"), tmp_path / "cage.off", "--json",
                             "--clearance", "0.002", "--samples", "1000", "--seed", "7")
    assert code == 0, err
    check = autocage.check(*hand, CV, CF, clearance=0.002, samples=1000, seed=7)
    assert without_times(check) == without_times(json.loads(out))


def test_check_finds_what_is_wrong(hand, hand_cage):
    V, F = hand
    CV, CF, _ = hand_cage
    opened = autocage.check(V, F, CV, CF[1:])
    assert opened["valid"] is False and opened["reason"].startswith("not closed")
    assert opened["checks"][0]["status"] == "failed" and opened["counts"]["boundary_edges"] == 3
    # A clearance wider than the cage's distance to the model is contact.
    close = autocage.check(V, F, CV, CF, clearance=0.2)
    assert close["valid"] is False and close["checks"][4]["status"] == "failed"
    assert close["counts"]["contact_faces"] > 0


def test_invalid_cage_raises_with_what_was_made(tmp_path, hand):
    # The paper's collision rule keeps net edges off model faces, not the cage off itself: at 40
    # faces the hand's cage crosses itself, and the check refuses it as the command does.
    V, F = hand
    with pytest.raises(autocage.CageError) as e:
        autocage.generate(V, F, faces=40, collision="paper")
    CV, CF = e.value.cage
    assert e.value.report["check"]["valid"] is False
    assert str(e.value) == "the cage is not valid: " + e.value.report["check"]["reason"]
    cage = tmp_path / "cage.obj"
    code, _, err = run_cli("generate", asset("hand.off"), "-o", cage, "--faces", "40",
                           "--collision", "paper")
    assert code == 1 and not cage.exists()
    assert err.strip().splitlines()[-1] == f"error: {cage}: not written, {e.value}"
    unchecked = autocage.generate(V, F, faces=40, collision="paper", validate=False)
    assert np.array_equal(unchecked[0], CV) and np.array_equal(unchecked[1], CF)


def test_gil_is_released(hand):
    # While another thread generates, this one keeps running: the longest pause it sees is a
    # small part of the call (with the GIL held throughout it would be all of it).
    V, F = hand
    done = threading.Event()
    span = []

    def work():
        t0 = time.perf_counter()
        autocage.generate(V, F, net="hull", max_iter=200, validate=False)
        span.append(time.perf_counter() - t0)
        done.set()

    worker = threading.Thread(target=work)
    last, longest = time.perf_counter(), 0.0
    worker.start()
    while not done.is_set():
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
        time.sleep(0.001)
    worker.join()
    assert span[0] > 0.05
    assert longest < 0.5 * span[0]


def test_small_model(tmp_path):
    V, F = cube()
    CV, CF, report = autocage.generate(V, F)
    assert report["check"]["valid"]
    # Every cube corner inside the cage's box, the cage a little larger than the cube.
    assert (CV.min(axis=0) < 0).all() and (CV.max(axis=0) > 1).all()
