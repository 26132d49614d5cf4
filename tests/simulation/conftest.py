import dataclasses

import pytest

from forcecoef.scenario import load_scenario


@pytest.fixture(scope="session")
def thesis_scenario():
    """Table 3.4's cut: 2 flutes, D = 20 mm, helix 25 deg, b = 2 mm, c = 0.107 mm, 7000 rpm."""
    return load_scenario("scenario_peripheral")


def with_cut(scenario, **changes):
    return dataclasses.replace(scenario, cut=dataclasses.replace(scenario.cut, **changes))


def with_tool(scenario, **changes):
    return dataclasses.replace(scenario, tool=dataclasses.replace(scenario.tool, **changes))
