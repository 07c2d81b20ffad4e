"""Layout files: the bundled arenas load, and malformed files fail with the file and field named."""

import json
import math

import pytest
import yaml

from envs.car.layouts import LAYOUT_DIR, LayoutError, load_layout, parse_layout
from envs.car.scene import Keepout, Operator, disc_is_free, sample_position

GOOD = {
    "arena_size": 2.0,
    "blocks": [{"center": [1.0, 1.0], "size": [0.4, 0.1]}],
    "start": {"regions": [{"low": [0.2, 0.2], "high": [0.5, 0.5]}], "heading_deg": [0, 90]},
    "target": {"regions": [{"low": [1.5, 1.5], "high": [1.8, 1.8]}]},
}


@pytest.mark.parametrize("name", ["car_static_a", "car_static_b", "car_static_c", "car_dynamic", "car_maze_a",
                                  "car_maze_b", "car_maze_c", "car_maze_dynamic"])
def test_bundled_layouts_load_and_leave_room_to_start_and_hide_the_target(name):
    layout = load_layout(name)
    assert layout.name == name and layout.arena_size in (1.6, 2.0) and layout.blocks
    import numpy as np

    rng = np.random.default_rng(0)
    for _ in range(20):
        target = sample_position(rng, layout.target, 0.045, layout.blocks, layout.arena_size, what="target")
        start = sample_position(rng, layout.start, 0.134, layout.blocks, layout.arena_size,
                                (Keepout(target, 0.06),), what="start")
        assert disc_is_free(start, 0.134, layout.blocks, layout.arena_size)
    assert any(not b.movable for b in layout.blocks) == name.endswith("dynamic")


def test_json_layout_and_defaults(tmp_path):
    path = tmp_path / "mine.json"
    path.write_text(json.dumps(GOOD))
    layout = load_layout(path)
    assert layout.name == "mine" and layout.wall_height == 0.30 and layout.block_height == 0.15
    assert layout.blocks[0].half == (0.2, 0.05) and layout.blocks[0].movable
    assert layout.start.heading == pytest.approx((0.0, math.pi / 2))
    assert layout.target.heading == pytest.approx((-math.pi, math.pi))


def broken(**changes):
    data = yaml.safe_load(yaml.safe_dump(GOOD))
    for dotted, value in changes.items():
        node, *path = data, *dotted.split(".")
        for part in path[:-1]:
            node = node[int(part)] if part.isdigit() else node[part]
        last = path[-1]
        if value is KeyError:
            del node[last]
        elif last.isdigit():
            node[int(last)] = value
        else:
            node[last] = value
    return data


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"arena_size": KeyError}, "arena_size' is missing"),
        ({"arena_size": -1}, "arena_size' must be > 0"),
        ({"blocks.0.size": [0.4]}, "blocks[0].size' must be a list of 2 numbers"),
        ({"blocks.0.center": [3.0, 1.0]}, "blocks[0].center' [3.0, 1.0] lies outside"),
        ({"blocks.0.colour": "red"}, "blocks[0].colour' is not known"),
        ({"blocks.0.movable": "yes"}, "blocks[0].movable' must be true or false"),
        ({"start.regions": []}, "start.regions' must be a non-empty list"),
        ({"start.regions.0.low": [0.6, 0.2]}, "start.regions[0]' has low [0.6, 0.2] > high"),
        ({"start.heading_deg": [90, 0]}, "start.heading_deg' has low"),
        ({"target.heading_deg": [0, 1]}, "target.heading_deg' is not known"),
        ({"target": KeyError}, "target' is missing"),
        ({"wall_height": "tall"}, "wall_height' must be a finite number"),
        ({"blockz": []}, "blockz' is not known"),
    ],
)
def test_malformed_layout_names_the_field(changes, field):
    with pytest.raises(LayoutError) as err:
        parse_layout(broken(**changes), "bad.yaml")
    assert "layout bad.yaml" in str(err.value) and field in str(err.value)


def test_missing_unknown_and_unparsable_files(tmp_path):
    with pytest.raises(LayoutError, match="'nowhere' is not known; allowed: car_dynamic, car_maze_a"):
        load_layout("nowhere")
    with pytest.raises(LayoutError, match="does not exist"):
        load_layout(tmp_path / "absent.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("arena_size: [1, 2\n")
    with pytest.raises(LayoutError, match="cannot be parsed"):
        load_layout(bad)
    assert LAYOUT_DIR.is_dir()


def test_operator_moves_only_movable_blocks_and_keeps_clear_of_keepouts():
    import numpy as np

    layout = load_layout("car_dynamic")
    rules = Operator(every_steps=2, blocks_per_move=3, max_shift=0.3, gap=0.05)
    rng = np.random.default_rng(1)
    car = Keepout((0.4, 0.4), 0.134)
    blocks, total = layout.blocks, 0
    for _ in range(30):
        new, moved = rules.rearrange(rng, blocks, layout.arena_size, (car,))
        total += len(moved)
        for i, (old, b) in enumerate(zip(blocks, new)):
            if i in moved:
                assert old.movable and math.dist(old.center, b.center) <= 0.3 + 1e-9
            else:
                assert old == b
        assert disc_is_free(car.center, car.radius, new, layout.arena_size)
        blocks = new
    assert total > 30
    assert [rules.due(k) for k in range(5)] == [False, False, True, False, True]
