"""generate(faces=[...]) makes the command line's nested cages, each a cage of the finer one."""
import json

import numpy as np
import pytest

import autocage
from conftest import asset, run_cli
from test_generate import without_times


def test_levels_are_the_command_lines(tmp_path, hand):
    V, F = hand
    levels = autocage.generate(V, F, faces=[600, 200, 60], shell_cell=0.03)
    assert isinstance(levels, list) and len(levels) == 3

    code, _, err = run_cli("generate", asset("hand.off"), "-o", tmp_path / "cage.obj",
                           "--faces", "600,200,60", "--shell-cell", "0.03",
                           "--report", tmp_path / "report.json")
    assert code == 0, err
    cli_levels = json.loads((tmp_path / "report.json").read_text())["levels"]
    for (CV, CF, report), budget, cli_report in zip(levels, [600, 200, 60], cli_levels):
        cli_V, cli_F = autocage.load(tmp_path / f"cage.{budget}.obj")
        assert np.array_equal(CV, cli_V) and np.array_equal(CF, cli_F)
        assert without_times(report) == without_times(cli_report)
        assert report["budget"] == budget and report["parameters"]["faces"] == budget
        assert len(CF) <= budget


def test_each_level_encloses_the_finer_one(hand):
    V, F = hand
    levels = autocage.generate(V, F, faces=(300, 100))
    finer = (V, F)
    for i, (CV, CF, report) in enumerate(levels):
        assert report["level"] == i + 1
        assert report["around"] == ("model" if i == 0 else f"level {i}")
        assert report["model"]["faces"] == len(finer[1])
        assert report["check"]["valid"]
        assert autocage.check(*finer, CV, CF)["valid"]
        assert autocage.check(V, F, CV, CF)["valid"]
        finer = (CV, CF)


def test_one_budget_in_a_list_is_a_list_of_the_plain_cage(hand, hand_cage):
    (CV, CF, report), = autocage.generate(*hand, faces=[300])
    assert np.array_equal(CV, hand_cage[0]) and np.array_equal(CF, hand_cage[1])
    assert report["level"] == 1 and report["budget"] == 300
    assert len(autocage.generate(*hand, faces=np.array([300, 100]))) == 2


def test_a_failed_level_raises_with_the_levels_made(hand):
    V, F = hand
    with pytest.raises(autocage.CageError) as e:
        autocage.generate(V, F, faces=[300, 100], collision="paper")
    assert str(e.value).startswith("the cage of level 1 (300 faces) is not valid around the model: ")
    assert len(e.value.levels) == 1
    CV, CF = e.value.cage
    assert np.array_equal(CV, e.value.levels[-1][0])
    assert e.value.report["check"]["valid"] is False


@pytest.mark.parametrize("faces, message", [
    ([100, 300], "strictly decreasing"),
    ([300, 300], "strictly decreasing"),
    ([300, 0], "no 0"),
    ([300, -1], "faces"),
    ([300, 1.5], "faces"),
    ([300, "x"], "faces"),
    ([], "empty list"),
])
def test_bad_lists_raise_value_error(hand, faces, message):
    with pytest.raises(ValueError, match=message):
        autocage.generate(*hand, faces=faces)
