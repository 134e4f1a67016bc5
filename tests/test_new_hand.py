"""The new-hand flow of docs/new-hand.md, end to end in a temporary folder.

`sdx hands new` writes a plugin; instead of running pip, the test puts the plugin folder and a
`*.dist-info/entry_points.txt` (what pip would write) on sys.path, then finds the hand through
entry-point discovery like any installed plugin.
"""

from __future__ import annotations

import importlib.util
import json

import pytest
import tomllib
import torch
import yaml

from sdx.cli import main


def test_new_hand_is_discovered_checked_and_tested(
    tmp_path, make_distribution, capsys, monkeypatch
):
    assert main(["hands", "new", "pincer", "--out", str(tmp_path)]) == 0
    root = tmp_path / "pincer"
    for relative in (
        "pyproject.toml",
        "README.md",
        "sdx_hand_pincer/__init__.py",
        "sdx_hand_pincer/hand.yaml",
        "sdx_hand_pincer/pincer.urdf",
        "tests/test_pincer.py",
    ):
        assert (root / relative).is_file(), relative
    capsys.readouterr()

    # What `pip install` would register, read from the plugin's own pyproject.
    project = tomllib.loads((root / "pyproject.toml").read_text())["project"]
    entry_points = project["entry-points"]
    assert entry_points == {"sdx.hands": {"pincer": "sdx_hand_pincer:spec"}}
    monkeypatch.syspath_prepend(str(root))
    make_distribution(project["name"], entry_points)

    assert main(["hands", "list", "--json"]) == 0
    listed = {row["name"]: row for row in json.loads(capsys.readouterr().out)}
    assert listed["pincer"]["status"] == "ok"
    assert (listed["pincer"]["dof"], listed["pincer"]["actuated"], listed["pincer"]["fingers"]) == (
        4,
        4,
        2,
    )
    assert listed["pincer"]["source"] == "sdx-hand-pincer 1.0"

    assert main(["hands", "check", "pincer"]) == 0
    assert "pincer (sdx-hand-pincer): PASS" in capsys.readouterr().out

    # The test file the scaffold wrote passes too.
    spec = importlib.util.spec_from_file_location(
        "test_pincer_generated", root / "tests" / "test_pincer.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.test_conforms_to_sdx()
    module.test_joint_counts()


def test_new_hand_from_a_urdf_drafts_its_fingers(tmp_path, tiny_hand, capsys):
    assert (
        main(
            [
                "hands",
                "new",
                "copy",
                "--urdf",
                str(tiny_hand.parent / "hand.urdf"),
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    text = (tmp_path / "copy" / "sdx_hand_copy" / "hand.yaml").read_text()
    assert (
        "thumb: [finger_a_1, finger_a_2]" in text and "fingertips: [finger_a_2, finger_b_2]" in text
    )
    assert "approach: [0, 1.000, 0]" in text and "fingers_axis: [0, 0, 1.000]" in text
    capsys.readouterr()
    assert main(["hands", "check", str(tmp_path / "copy" / "sdx_hand_copy" / "hand.yaml")]) == 0


@pytest.mark.parametrize("name", ["allegro", "barrett", "leap", "robotiq3f", "shadow", "xhand"])
def test_drafts_name_fingers_and_place_keypoints_as_the_built_in_hands_do(name, tmp_path):
    """From a built-in hand's URDF alone, the draft finds its thumb (the finger off the row of
    knuckles) and names the others from the thumb's side, as the built-in hand.yaml does; the
    drafted keypoints load."""
    from sdx.hands import load_hand
    from sdx.hands.config import load_hand_config
    from sdx.hands.scaffold import draft_hand_yaml

    built_in = load_hand(name, dtype=torch.float64)
    urdf = built_in.config.urdf
    text, _, _ = draft_hand_yaml("draft", urdf.path.name, urdf)
    drafted = yaml.safe_load(text)
    assert set(drafted["fingers"]) == set(built_in.config.fingers)
    for finger, links in drafted["fingers"].items():
        assert links[-1] in built_in.config.fingers[finger], (finger, links)
    (tmp_path / urdf.path.name).write_text(urdf.text)
    (tmp_path / "hand.yaml").write_text(text)
    config = load_hand_config(tmp_path / "hand.yaml")
    assert {"wrist", "thumb_tip", "index_tip"} <= set(config.keypoints)


def test_draft_lists_the_pairs_that_overlap_at_the_open_preset(tmp_path):
    """LEAP's published palm box holds its thumb's first links: the draft finds exactly the two
    pairs that the built-in hand (and Menagerie's model) exclude."""
    from sdx.hands import load_hand

    urdf = load_hand("leap").config.urdf_path
    assert main(["hands", "new", "leapdraft", "--urdf", str(urdf), "--out", str(tmp_path)]) == 0
    text = (tmp_path / "leapdraft" / "sdx_hand_leapdraft" / "hand.yaml").read_text()
    drafted = yaml.safe_load(text)["ignore_collisions"]
    assert sorted(map(sorted, drafted)) == [
        ["hand_base_link", "thumb_dip"],
        ["hand_base_link", "thumb_pip"],
    ]
