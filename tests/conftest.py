"""Shared fixtures: the reference parameter sets and models; the BLAS kernels the run uses, in its header."""

import os
import shutil

import numpy as np
import pytest
from hypothesis import settings

from quartercar import build_model, get_parameter_set

# The same examples on every machine and run (no database in the current folder): a law checked for all inputs
# must not pass on one machine and fail on another by the draw.
settings.register_profile("quartercar", derandomize=True, database=None)
settings.load_profile("quartercar")
os.environ["MPLBACKEND"] = "Agg"  # figures to files, whatever the user's backend


@pytest.fixture(autouse=True)
def _two_cores(monkeypatch):
    """Commands run without --workers use every core: two here, as on CI, whatever this machine has (the
    results do not depend on it, but the time, memory and code path would)."""
    monkeypatch.setattr("quartercar.execution.available_cores", lambda: 2)


@pytest.fixture(autouse=True)
def _no_code_allowed_from_the_environment(monkeypatch):
    """A developer's QUARTERCAR_ALLOW_CODE must not change what the refusal tests see."""
    monkeypatch.delenv("QUARTERCAR_ALLOW_CODE", raising=False)


@pytest.fixture(scope="session")
def c_class():
    return get_parameter_set("c-class")


@pytest.fixture(scope="session", params=["lfm", "hfm-rt", "hfm-rb", "hfm-rb-dual-path"])
def any_model(request):
    return build_model(request.param)


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def _blas() -> list[dict]:
    """numpy's and scipy's OpenBLAS (each wheel carries its own), as threadpoolctl reports them."""
    import scipy.linalg  # noqa: F401  (loads scipy's BLAS)
    from threadpoolctl import threadpool_info

    return [i for i in threadpool_info() if i.get("user_api") == "blas"]


def pytest_report_header(config):
    return "BLAS: " + "; ".join(
        f"{i['internal_api']} {i.get('version')} kernels {i.get('architecture')} on {i['num_threads']} threads"
        for i in _blas()
    )


def pytest_sessionstart(session):
    """The numerics pass of .ci/run says what it expects: kernels other than the default run's
    (``QUARTERCAR_KERNELS_OTHER_THAN``) or a thread count (``QUARTERCAR_BLAS_THREADS``); a run that did not get
    them stops, since it would prove nothing."""
    other_than = os.environ.get("QUARTERCAR_KERNELS_OTHER_THAN")
    threads = os.environ.get("QUARTERCAR_BLAS_THREADS")
    for info in _blas():
        if other_than and info.get("architecture") in other_than.split():
            pytest.exit(f"the numerics pass was to run other kernels than {other_than}, got {info}", returncode=3)
        if threads and info["num_threads"] != int(threads):
            pytest.exit(f"the numerics pass was to run on {threads} BLAS threads, got {info}", returncode=3)


#: Chromium as this machine's probe starts it: headless, no sandbox as root, no calls home (the closed network
#: refuses them, many at a time).
CHROMIUM_ARGS = (
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
)


@pytest.fixture(scope="session")
def chromium() -> tuple[str, tuple[str, ...]]:
    """``(path, arguments)`` of Debian's Chromium (skips, saying why, where there is none)."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name), CHROMIUM_ARGS
    pytest.skip("no Chromium on this machine (.ci/run installs Debian's chromium)")
