"""Paths the tests need, from the environment ctest sets (tests/CMakeLists.txt)."""
import os

import pytest


def _need(name):
    value = os.environ.get(name)
    if not value:
        pytest.fail(f"{name} is not set: run these tests through ctest (python_api)")
    return value


@pytest.fixture(scope="session")
def peglab_cli():
    return _need("PEGLAB_CLI")


@pytest.fixture(scope="session")
def source_dir():
    return _need("PEGLAB_SOURCE_DIR")


@pytest.fixture(scope="session")
def example_plugin():
    return _need("PEGLAB_EXAMPLE_PLUGIN")
