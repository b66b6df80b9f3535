"""Shared fixtures: the paper's example evaluated once per test session."""

import pytest

from strainwave.design.files import paper_example
from strainwave.design.pipeline import evaluate


@pytest.fixture(scope="session")
def example_design():
    return paper_example()


@pytest.fixture(scope="session")
def example(example_design):
    return evaluate(example_design)
