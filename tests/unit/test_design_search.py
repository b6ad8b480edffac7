"""The design search's pieces on checkable cases (analysis.studies.design.search): the moves'
neighbourhood, the energy, the temperature ladder, the descent and the tempering on toy
objectives with a planted optimum, the starts' spread; and the exhaustive space the default
study enumerates."""

import math
from itertools import combinations

import numpy as np
import pytest

from analysis.studies.design import search
from analysis.studies.design import space as design


class Toy:
    """An evaluator of a toy objective: evaluate(orders) -> signed values (minimised), with the
    Evaluator's lookup (each order computed once) and its steel_on_the_wall."""

    steel_on_the_wall = True

    def __init__(self, objective):
        self.objective, self.values = objective, {}

    def __call__(self, orders):
        for o in orders:
            if o not in self.values:
                self.values[o] = self.objective(o)
        return [self.values[o] for o in orders]


def orders_of(n_stiff, n_soft):
    """Every order of the inventory with a stiff bead on the wall."""
    n = n_stiff + n_soft - 1
    return ["".join("P" if i in soft else "S" for i in range(n)) + "S"
            for soft in combinations(range(n), n_soft)]


def random_objective(n_stiff, n_soft, seed):
    """Every order of the inventory a random value in [1, 2): no structure for a descent to
    follow, many local minima."""
    every = orders_of(n_stiff, n_soft)
    rng = np.random.default_rng(seed)
    return dict(zip(every, 1.0 + rng.random(len(every)), strict=True))


def mismatches(a, b):
    return sum(x != y for x, y in zip(a, b, strict=True))


def test_the_neighbourhood_of_a_small_order_is_every_order_one_swap_away():
    # SSPP above the wall's S: the 6 orders of two S and two P but itself and PPSS (two
    # swaps away); relocating one bead reaches nothing a swap does not, here
    assert search.neighbours("SSPPS", True) == ["PSPSS", "PSSPS", "SPPSS", "SPSPS"]
    # without the wall constraint the bottom bead moves too
    assert "SSPSP" in search.neighbours("SSPPS", False)


def test_every_proposal_is_a_neighbour_and_every_neighbour_is_proposed():
    rng = np.random.default_rng(3)
    order = "SPSSPSSPSS"
    around = set(search.neighbours(order, True))
    proposed = {search.propose(rng, order, True) for _ in range(4000)}
    # 4000 draws over fewer than 100 neighbours, each drawn with probability >= 1/(3 * 9 * 9):
    # missing one has probability < 100 * exp(-4000/243) ~ 7e-6
    assert proposed == around
    for o in around:  # the inventory and the steel on the wall kept
        assert sorted(o) == sorted(order) and o[-1] == "S"


def test_the_energy_is_the_log_of_the_objective_with_smaller_better():
    assert search.energy(2.0) == math.log(2.0)
    # a maximised objective is signed negative: a larger one (-3) has the lower energy
    assert search.energy(-3.0) < search.energy(-2.0)
    assert search.energy(-2.0) == -math.log(2.0)


def test_the_ladder_is_geometric_from_the_initial_to_the_final_temperature():
    # rel 1e-15: a power of a ratio of floats, rounded
    assert search.ladder(0.2, 0.002, 3) == pytest.approx([0.2, 0.02, 0.002], rel=1e-15)
    assert search.ladder(0.2, 0.002, 1) == [0.002]


def test_the_descent_ends_on_the_planted_optimum_of_a_distance_objective():
    planted = "PSSPSSSPS"
    toy = Toy(lambda o: 1.0 + mismatches(o, planted))  # a swap of two wrong beads lowers it by 2
    for start in ("SSSSSPPPS", "PPPSSSSSS", "SPSPSPSSS"):
        found, value, steps = search.descend(start, toy([start])[0], toy)
        assert found == planted and value == 1.0
        assert steps <= mismatches(start, planted) // 2  # each step mends at least two beads


def test_the_tempering_finds_a_planted_optimum_of_a_rugged_objective():
    # 6 S + 3 P: 56 orders with S on the wall, each a random value in [1, 2) (no structure for
    # a descent to follow) but one planted at 0.5
    values = random_objective(6, 3, 11)
    planted = sorted(values)[17]
    values[planted] = 0.5
    spec = {"replicas": 4, "sweeps": 60, "seed": 2, "polish": False,
            "temperature": {"initial": 0.5, "final": 0.01}}
    found = [search.temper(spec, start, Toy(values.__getitem__), 6, 3) for start in range(4)]
    assert all(f["best"] == planted and f["signed"] == 0.5 for f in found)
    assert found[0]["proposals"] == 4 * 61
    again = search.temper(spec, 0, Toy(values.__getitem__), 6, 3)
    assert again == found[0]  # the seed fixes every draw


def test_the_polish_leaves_each_start_on_a_local_minimum():
    values = random_objective(6, 3, 5)
    spec = {"replicas": 2, "sweeps": 3, "seed": 0, "polish": True,
            "temperature": {"initial": 0.2, "final": 0.01}}
    toy = Toy(values.__getitem__)
    for start in range(3):
        end = search.temper(spec, start, toy, 6, 3)
        assert end["signed"] <= end["tempered_signed"]
        assert all(values[o] >= end["signed"] for o in search.neighbours(end["best"], True))


def test_the_spread_says_how_far_each_start_ended_above_the_best():
    starts = [{"objective": 0.61}, {"objective": 0.6161}, {"objective": 0.679}]
    spread = search.start_spread(starts, 0.61, 1.0)
    assert (spread["lowest"], spread["highest"], spread["best"]) == (0.61, 0.679, 0.61)
    # rel 1e-12: differences of decimals that floats hold to ~1e-16
    assert spread["excess_rel"] == pytest.approx([0.0, 0.01, 0.069 / 0.61], rel=1e-12)
    assert search.start_spread([], 0.61, 1.0) is None


def test_every_arrangement_of_the_default_inventory_in_at_most_seven_blocks_is_counted_once():
    # sum over b <= 7 blocks of C(21, p_S - 1) C(9, p_P - 1), steel on the wall
    assert design.count_block_arrangements(22, 10, 7, True) == 57_541
    listed = list(design.block_arrangements(22, 10, 7, True))
    assert len(listed) == len(set(listed)) == 57_541
    assert max(len(design.blocks(o)) for o in listed) == 7


def test_kicks_end_no_higher_than_the_polish_they_start_from():
    # the same seed: the tempering and the polish draw the same numbers, the kicks come after
    values = random_objective(8, 4, 9)
    spec = {"replicas": 2, "sweeps": 2, "seed": 0, "polish": True,
            "temperature": {"initial": 0.2, "final": 0.01}}
    kicked_spec = {**spec, "kicks": {"count": 4, "moves": 3}}
    improved = 0
    for start in range(4):
        plain = search.temper(spec, start, Toy(values.__getitem__), 8, 4)
        kicked = search.temper(kicked_spec, start, Toy(values.__getitem__), 8, 4)
        assert kicked["tempered"] == plain["tempered"]
        assert kicked["signed"] <= plain["signed"]
        improved += kicked["kicks_improved"]
    assert improved > 0  # a random objective has many local minima: some kick finds a lower one


def test_the_block_neighbourhood_of_a_small_order_is_every_block_put_elsewhere():
    # SPPS above the wall's S: its blocks S, PP, S each put back at every other place
    # (S on top of PP: PSPS, below it: PPSS; PP below both S: SSPP; the last S between the
    # P: SPSP), the bottom bead kept
    assert search.block_neighbours("SPPSS", True) == ["PPSSS", "PSPSS", "SPSPS", "SSPPS"]
    # in so short an order each of them is also one single move (moving PP past an S is
    # relocating that S); in a longer one not (test_the_block_polish_reaches_an_optimum_...)
    assert search.neighbours("SPPSS", True) == search.block_neighbours("SPPSS", True)


def test_every_block_move_proposed_is_a_block_neighbour_and_every_one_is_proposed():
    rng = np.random.default_rng(4)
    order = "SSPPPSSPSSSS"
    singles = set(search.neighbours(order, True))
    blocky = set(search.block_neighbours(order, True))
    proposed = {search.propose(rng, order, True, block_moves=True) for _ in range(8000)}
    # 8000 draws; a block move is drawn with probability >= 1/4 * 1/5 blocks * 1/11 places
    # = 1/220: missing one of the < 60 has probability < 60 * exp(-8000/220) ~ 1e-14
    assert proposed == singles | blocky
    for o in blocky:  # the inventory and the steel on the wall kept
        assert sorted(o) == sorted(order) and o[-1] == "S"


def test_without_block_moves_the_proposals_draw_what_they_drew_before():
    # the same seed proposes the same moves as the three-kind propose did: studies without
    # block_moves search exactly as before
    a, b = np.random.default_rng(9), np.random.default_rng(9)
    order = "SPSSPSSPSS"
    assert [search.propose(a, order, True) for _ in range(50)] == \
        [search.propose(b, order, True, block_moves=False) for _ in range(50)]


def test_the_block_polish_reaches_an_optimum_a_single_move_cannot():
    # a planted optimum one block move from the start (the PPP block put on top) but more than
    # one single move away; every other order is worse than the start: the single moves'
    # descent stays, the variable-neighbourhood descent reaches the planted order
    start, planted = "SSPPPSSSS", "PPPSSSSSS"
    assert planted not in search.neighbours(start, True)
    assert planted in search.block_neighbours(start, True)
    values = {start: 1.5, planted: 0.5}
    toy = Toy(lambda o: values.get(o, 2.0))
    assert search.polish(start, 1.5, toy, block_moves=False) == (start, 1.5, 0)
    assert search.polish(start, 1.5, toy, block_moves=True) == (planted, 0.5, 1)


def test_the_block_polish_ends_on_a_minimum_of_both_neighbourhoods_and_finds_the_optimum():
    # 6 S + 3 P (56 orders) with random values: from every order the polish ends where no
    # single and no block move is lower; a block-distance objective (how many of the
    # planted order's beads are out of place) it solves from every start, as the exhaustive
    # enumeration's optimum
    values = random_objective(6, 3, 13)
    toy = Toy(values.__getitem__)
    for order in orders_of(6, 3):
        end, value, _ = search.polish(order, values[order], toy, block_moves=True)
        assert value == values[end] <= values[order]
        assert all(values[o] >= value for o in search.neighbours(end, True))
        assert all(values[o] >= value for o in search.block_neighbours(end, True))
    planted = "SPPSSSPSS"
    toy = Toy(lambda o: 1.0 + mismatches(o, planted))
    best = min(orders_of(6, 3), key=lambda o: toy([o])[0])
    assert best == planted
    for order in orders_of(6, 3):
        assert search.polish(order, toy([order])[0], toy, block_moves=True)[:2] == (planted, 1.0)
