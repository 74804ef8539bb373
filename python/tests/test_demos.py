"""Demonstrations from Python: the stored JSON format, recording from an
expert plan with a sketch and an alignment, and the file reader's checks."""

import hashlib
import json
import pathlib

import pytest

import plots
from conftest import CORRIDOR_BLOCKS, REPOSITORY, Corridor


def test_load_gives_the_committed_file_and_its_hash():
    path = REPOSITORY / "data" / "demos" / "island.json"
    demo = plots.load_demonstration(str(path))
    assert demo.environment == "island" and demo.source == str(path)
    assert demo.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()
    assert demo.observations == json.loads(path.read_text())["observations"]
    assert demo.horizon == len(demo.observations) - 1
    assert demo.sha256 == plots.demonstration("island").sha256


def test_save_and_load_round_trip(tmp_path):
    demo = plots.record_demonstration(Corridor, blocks=CORRIDOR_BLOCKS, environment_name="corridor")
    path = tmp_path / "corridor.json"
    demo.save(str(path))
    again = plots.Demonstration.load(str(path))
    assert (again.observations, again.sketch, again.alignment) == (demo.observations, demo.sketch, demo.alignment)
    assert again.sha256 == hashlib.sha256(path.read_bytes()).hexdigest() == demo.sha256
    assert plots.Demonstration.from_json(path.read_text()).observations == demo.observations


def test_recording_from_blocks_gives_the_sketch_and_alignment():
    demo = plots.record_demonstration(Corridor, blocks=CORRIDOR_BLOCKS, environment_name="corridor")
    assert demo.observations == [[0], [1], [2], [1], [0], [1]]
    assert demo.sketch == ["out", "back", "out"] and demo.alignment == [0, 2, 4]


def test_recording_on_a_registered_environment_matches_its_rollout():
    plan = plots.learn("gem", agent="bps", seed=1).plan
    demo = plots.record_demonstration("gem", plan=plan)
    assert demo.environment == "gem"
    assert demo.observations == plots.demonstration("gem").observations


def test_a_demonstration_from_values_is_checked_like_a_file():
    demo = plots.Demonstration("corridor", [[0], [1], [2]], sketch=["out"], alignment=[0])
    assert demo.horizon == 2 and demo.sketch == ["out"]
    with pytest.raises(plots.InputError, match="observations"):
        plots.Demonstration("corridor", [[0], [1, 2]])
    with pytest.raises(plots.InputError, match="alignment"):
        plots.Demonstration("corridor", [[0], [1], [2]], sketch=["a", "b"], alignment=[0, 5])


def test_a_malformed_file_names_the_file_and_the_field(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"environment": "island", "observations": [[1, 2], [3]]}')
    with pytest.raises(plots.InputError, match="bad.json") as error:
        plots.load_demonstration(str(path))
    assert "observations" in str(error.value)
    with pytest.raises(plots.InputError, match="missing.json"):
        plots.load_demonstration(str(tmp_path / "missing.json"))


def test_record_needs_exactly_one_of_plan_blocks_and_policy():
    with pytest.raises(plots.InputError, match="exactly one"):
        plots.record_demonstration(Corridor, environment_name="corridor")
    with pytest.raises(plots.InputError, match="exactly one of plan=, blocks= and policy= \\(got plan, policy\\)"):
        plots.record_demonstration(Corridor, plan=[2], policy=lambda observation: 2)
    with pytest.raises(plots.ActionOutOfRange):
        plots.record_demonstration(Corridor, plan=[5], environment_name="corridor")
    assert issubclass(plots.ActionOutOfRange, IndexError)
