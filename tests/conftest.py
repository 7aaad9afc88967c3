"""Shared fixtures: the reference parameter sets and models."""

import numpy as np
import pytest

from quartercar import build_model, get_parameter_set


@pytest.fixture(scope="session")
def c_class():
    return get_parameter_set("c-class")


@pytest.fixture(scope="session", params=["lfm", "hfm-rt", "hfm-rb", "hfm-rb-dual-path"])
def any_model(request):
    return build_model(request.param)


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
