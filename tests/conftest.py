"""Test configuration: a deterministic hypothesis profile and shared fixtures."""

import os

import pytest
from hypothesis import HealthCheck, settings

# Deterministic by default so that CI and a developer see the same examples;
# SHAPEDIAM_HYPOTHESIS=dev gives random exploration locally.
settings.register_profile(
    "ci",
    derandomize=True,
    database=None,
    deadline=None,
    max_examples=60,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
settings.register_profile("dev", deadline=None, max_examples=300)
settings.load_profile(os.environ.get("SHAPEDIAM_HYPOTHESIS", "ci"))


@pytest.fixture
def shapes():
    from tests import shapes as s

    return s
