"""The clearance-weighted goal distance (envs/sim/safe_path_field.py, goal_metric: safe_path)."""

import math

import numpy as np
import pytest

from envs.sim.path_distance import PathDistance
from envs.sim.safe_path_field import SafePathField, solve_eikonal

R, GOAL = 0.25, (8.0, 8.0)
BOX_C, BOX_H = np.array([[4.5, 4.5]]), np.array([[1.0, 1.0]])
NONE = np.zeros((0, 2))


def field(centers=BOX_C, half=BOX_H, margin=0.0, cost=4.0, goal=GOAL):
    return SafePathField(goal, centers, half, R, 10.0, margin, cost)


def test_the_sweeps_solve_a_plane_wave_exactly():
    # u = x along a row of pinned nodes: the first-order upwind scheme is exact for a wave along the grid axis
    fixed = np.full((6, 4), np.inf)
    fixed[0, :] = 0.0
    u = solve_eikonal(np.ones((6, 4)), fixed, 0.5, max_sweeps=50)
    assert np.allclose(u, 0.5 * np.arange(6)[:, None] * np.ones((1, 4)))


def test_in_open_space_it_is_close_to_the_straight_line_and_points_at_the_goal():
    free = field(NONE, NONE)
    for x, y in [(1.0, 1.0), (2.0, 7.5), (6.3, 1.2), (1.4, 4.1)]:
        d, ux, uy = free.query(x, y)
        line = math.hypot(GOAL[0] - x, GOAL[1] - y)
        assert d == pytest.approx(line, rel=0.05)
        cos = (ux * (GOAL[0] - x) + uy * (GOAL[1] - y)) / line
        assert cos > math.cos(math.radians(6.0))


def test_without_a_margin_it_follows_the_exact_shortest_path_round_a_box():
    exact = PathDistance(GOAL, BOX_C, BOX_H, R, 10.0)
    grid = field()
    for x, y in [(1.0, 1.0), (2.0, 4.0), (4.5, 2.0), (3.0, 6.0)]:
        d = grid.query(x, y)[0]
        assert d == pytest.approx(exact.query(x, y)[0], rel=0.03)
        assert d > math.hypot(GOAL[0] - x, GOAL[1] - y) + 0.05  # the box is across the straight line


def test_inside_the_margin_the_descent_leads_out_of_it():
    # 0.5 m below the box's south face, inside the 0.9 m margin: without a margin the cheapest way starts along
    # the face (slightly towards the box's side); with one it first backs away from the box
    plain, safe = field().query(4.5, 3.0), field(margin=0.9).query(4.5, 3.0)
    assert plain[2] > 0.0 and safe[2] < 0.0
    assert safe[0] > plain[0]  # the margin makes the way dearer, never cheaper
    far = (1.0, 8.0)  # with the goal in open view the margin changes little (only near the walls)
    assert field(margin=0.9).query(*far)[0] == pytest.approx(field().query(*far)[0], rel=0.05)


def test_a_gap_the_robot_fits_through_stays_open_and_a_narrower_one_is_closed():
    # a wall-like box across the arena from y = 0.4 (a 0.4 m gap below, under the 0.5 m diameter) to
    # y = 8.6 (a 1.4 m gap above): from the west the only way east is the upper gap, margin or not
    wall_c, wall_h = np.array([[5.0, 4.5]]), np.array([[0.5, 4.1]])
    start, goal = (3.0, 1.0), (7.0, 1.0)
    exact = PathDistance(goal, wall_c, wall_h, R, 10.0).query(*start)[0]
    assert exact > 14.0  # round the top: the lower gap is closed
    for margin in (0.0, 0.9):
        d, ux, uy = field(wall_c, wall_h, margin=margin, goal=goal).query(*start)
        assert math.isfinite(d) and d >= exact * 0.97 and uy > 0.9  # it heads north, to the open gap
    safe = field(wall_c, wall_h, margin=0.9, goal=goal).query(*start)[0]
    assert safe < exact * 2  # the narrow passage costs more per metre but is still taken


def test_a_point_touching_an_obstacle_steps_to_the_cheapest_reachable_node():
    grid = field(margin=0.9)
    d, ux, uy = grid.query(3.35, 4.5)  # 0.15 m from the box's west face: closer than the radius
    assert math.isfinite(d) and math.hypot(ux, uy) == pytest.approx(1.0) and ux < 0.0


def test_a_large_arena_gets_a_coarser_grid_and_the_same_distances():
    big = SafePathField((40.0, 40.0), NONE, NONE, R, 50.0, 0.0, 4.0)
    assert (big.n, big.spacing) == (201, 0.25)
    assert big.query(5.0, 5.0)[0] == pytest.approx(math.hypot(35.0, 35.0), rel=0.05)
    assert field(NONE, NONE).spacing == 0.1


def test_the_windowed_nearest_node_search_gives_the_whole_grid_answer():
    # points touching the box, deep inside it (the nearest reachable node is ~1.2 m away, beyond the first
    # window) and inside a pocket walled off from the goal (its nodes are all unreachable, so the search widens
    # until it reaches the far side of the walls)
    pocket_c = np.array([[4.5, 4.5], [1.0, 3.0], [1.0, 7.0], [2.5, 5.0]])
    pocket_h = np.array([[1.0, 1.0], [1.0, 0.3], [1.0, 0.3], [0.3, 2.3]])
    grid = field(pocket_c, pocket_h, margin=0.9)
    assert not grid._finite[10, 50]  # (1.0, 5.0) is inside the pocket, cut off from the goal
    rng = np.random.default_rng(0)
    points = [(3.35, 4.5), (4.5, 4.5), (4.9, 4.1), (1.0, 5.0), (0.3, 4.0), (0.02, 0.02), (9.99, 9.99)]
    points += [tuple(p) for p in rng.uniform(0.0, 10.0, size=(300, 2))]
    checked = 0
    for x, y in points:
        h = grid.spacing
        i, j = min(int(x / h), grid.n - 2), min(int(y / h), grid.n - 2)
        if grid._finite[i:i + 2, j:j + 2].all():
            continue  # query() interpolates there; the search is not used
        assert grid._nearest_finite(x, y) == grid._nearest_finite_everywhere(x, y)
        checked += 1
    assert checked > 30
