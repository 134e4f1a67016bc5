"""Every bad hand input gets one clear sentence naming the file and key, exit code 2, no traceback."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from sdx.cli import main


def run_cli(capsys, *argv: str) -> tuple[int, str]:
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.err


def edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, f"fixture text {old!r} not found"
    path.write_text(text.replace(old, new, 1))


CASES = {
    "malformed urdf": ("hand.urdf", "</robot>", "<robot>", r"hand\.urdf could not be parsed"),
    "missing urdf": (
        "hand.yaml",
        "urdf: hand.urdf",
        "urdf: nothere.urdf",
        r"nothere\.urdf does not exist",
    ),
    "missing mesh": (
        "hand.urdf",
        '<geometry><sphere radius="0.009"/></geometry>',
        '<geometry><mesh filename="meshes/none.stl"/></geometry>',
        r"refers to mesh 'meshes/none\.stl', which does not exist",
    ),
    "unknown joint": (
        "hand.yaml",
        "finger_a_joint_1: 1.0",
        "ghost_joint: 1.0",
        r"`presets\.closed\.ghost_joint` names joint 'ghost_joint', which is not a movable joint",
    ),
    "nan limit": (
        "hand.urdf",
        'lower="0" upper="1.6" effort="2"',
        'lower="nan" upper="1.6" effort="2"',
        r"(non-finite limit|could not be parsed)",
    ),
    "inverted limits": (
        "hand.urdf",
        'lower="0" upper="1.6" effort="2"',
        'lower="1.6" upper="0" effort="2"',
        r"lower limit 1\.6 above upper limit 0\.0; swap them",
    ),
    "non-unit normal": (
        "hand.yaml",
        "keypoints:",
        "  points:\n    - {link: palm, xyz: [0, 0.01, 0.04], normal: [0, 2, 0]}\nkeypoints:",
        r"`contacts\.points\[0\]\.normal` must be a unit vector",
    ),
    "unknown key": ("hand.yaml", "friction", "fricton", None),
    "unknown top key": (
        "hand.yaml",
        "side: right",
        "side: right\ncolour: red",
        r"`\(top level\)` has unknown key 'colour'",
    ),
    "preset out of limits": (
        "hand.yaml",
        "finger_a_joint_1: 1.0",
        "finger_a_joint_1: 3.0",
        r"`presets\.closed\.finger_a_joint_1` is 3\.0, outside the joint's limits",
    ),
    "bad yaml": ("hand.yaml", "approach: [0, 1, 0]", "approach: [0, 1, 0", r"is not valid YAML"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_hand_input_is_one_clear_sentence(case, tiny_hand, capsys):
    filename, old, new, message = CASES[case]
    if case == "unknown key":
        # The fixture has no friction key; add a misspelt one.
        tiny_hand.write_text(tiny_hand.read_text() + "fricton: 0.5\n")
        message = r"`\(top level\)` has unknown key 'fricton'"
    else:
        edit(tiny_hand.parent / filename, old, new)
    code, err = run_cli(capsys, "hands", "show", str(tiny_hand))
    assert code == 2
    assert "Traceback" not in err
    assert err.startswith("sdx: error: ")
    assert re.search(message, err), err
    assert len(err.strip().splitlines()) == 1


def test_unknown_hand_name(capsys):
    code, err = run_cli(capsys, "hands", "show", "xhnad")
    assert code == 2
    assert err.strip() == "sdx: error: no hand 'xhnad'; did you mean 'xhand'?"


def test_check_reports_a_broken_hand_without_raising(tiny_hand, capsys):
    edit(tiny_hand.parent / "hand.urdf", "</robot>", "<robot>")
    code = main(["hands", "check", str(tiny_hand)])
    out = capsys.readouterr().out
    assert code == 1
    assert "[FAIL] loads:" in out and "could not be parsed" in out


def test_new_with_a_bad_urdf_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/><joint name='j' type='revolute'>")
    out = tmp_path / "plugins"
    out.mkdir()
    code, err = run_cli(capsys, "hands", "new", "bad_hand", "--urdf", str(bad), "--out", str(out))
    assert code == 2 and "could not be parsed" in err
    assert list(out.iterdir()) == []


def test_new_refuses_bad_names_and_existing_folders(tmp_path, capsys):
    code, err = run_cli(capsys, "hands", "new", "Bad-Name", "--out", str(tmp_path))
    assert code == 2 and "must start with a letter" in err
    (tmp_path / "taken").mkdir()
    code, err = run_cli(capsys, "hands", "new", "taken", "--out", str(tmp_path))
    assert code == 2 and "already exists" in err


def test_a_urdf_given_as_a_hand_says_how_to_make_one(tiny_hand, capsys):
    urdf = tiny_hand.parent / "hand.urdf"
    code = main(["hands", "check", str(urdf)])
    out = capsys.readouterr().out
    assert code == 1
    assert "is a URDF, not a hand.yaml" in out and f"sdx hands new NAME --urdf {urdf}" in out
    code, err = run_cli(capsys, "hands", "show", str(urdf))
    assert code == 2 and "sdx hands new NAME --urdf" in err and "Traceback" not in err
