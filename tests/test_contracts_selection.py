"""Contracts of cablefk.learn.selection stated in its docstrings and not pinned elsewhere.

Checks: ``StoppingRule`` bounds (``min_rel_gain`` in [0, 1): 0 accepted, 1 refused; a bool
window refused; ``stop_min_rel_gain`` missing refused); ``done`` compares the best error up
to ``m - window`` with the best of the whole curve (not single values), with ``<=``;
``choice`` is inclusive at ``(1 + min_rel_gain) * min``; ``paper_rule_count`` breaks ties
towards fewer neurons; ``trim_to_budget`` accepts a budget of one neuron per output, costs
a drop relative to the starting value, and refuses a bool budget.
"""

from __future__ import annotations

import pytest

from cablefk.learn.selection import StoppingRule, paper_rule_count, trim_to_budget


def test_min_rel_gain_bounds():
    assert StoppingRule(1, 0.0).min_rel_gain == 0.0
    with pytest.raises(ValueError, match="stop_min_rel_gain"):
        StoppingRule(1, 1.0)
    with pytest.raises(ValueError, match="stop_window"):
        StoppingRule(True, 0.1)


def test_from_config_needs_min_rel_gain():
    with pytest.raises(ValueError, match="lolimot.stop_min_rel_gain"):
        StoppingRule.from_config({"stop_window": 3})
    rule = StoppingRule.from_config({"stop_window": 4, "stop_min_rel_gain": 0.25})
    assert (rule.window, rule.min_rel_gain) == (4, 0.25)


def test_done_is_inclusive_at_the_gain():
    # window 1: b(1) = 1.0, b(2) = 0.5, gain 0.5 = 0.5 * 1.0 exactly
    assert StoppingRule(1, 0.5).done([1.0, 0.5])
    assert not StoppingRule(1, 0.49).done([1.0, 0.5])


def test_done_compares_the_best_up_to_m_minus_window():
    # b(2) = min(0.5, 2.0) = 0.5 and b(3) = 0.5: nothing gained, stop.
    assert StoppingRule(1, 0.1).done([0.5, 2.0, 0.5])


def test_done_reads_the_best_of_the_whole_curve_not_the_last_value():
    # window 2: b(1) = 1.0, b(3) = 0.5 (not the last value 0.9): still falling.
    assert not StoppingRule(2, 0.1).done([1.0, 0.5, 0.9])


def test_choice_is_inclusive_at_the_bound():
    assert StoppingRule(1, 0.5).choice([1.0, 0.75, 0.5]) == 2  # 0.75 = 1.5 * 0.5


def test_paper_rule_ties_go_to_fewer_neurons():
    assert paper_rule_count([0.3, 0.5, 0.3], [0.5, 0.5, 0.5]) == 2  # 0.5 + 0 at 2 only
    assert paper_rule_count([0.5, 0.5, 0.5], [0.5, 0.5, 0.5]) == 1


def test_budget_of_one_neuron_per_output_is_accepted():
    flat = [3.0, 2.0, 1.0, 1.0, 1.0]
    steep = [3.0, 2.0, 1.5, 1.0, 0.5]
    assert trim_to_budget([flat, steep], [5, 5], 2) == [1, 1]
    assert trim_to_budget([flat, steep], [5, 5], 10) == [5, 5]  # at the budget: unchanged


def test_budget_cost_is_relative_to_the_starting_value():
    big = [10.0, 9.0]  # dropping costs 1.0, relative 1 / 9
    small = [0.2, 0.1]  # dropping costs 0.1, relative 0.1 / 0.1 = 1
    assert trim_to_budget([big, small], [2, 2], 3) == [1, 2]


def test_bool_budget_is_refused():
    with pytest.raises(ValueError, match="query_neuron_budget"):
        trim_to_budget([[1.0, 0.5]], [2], True)
