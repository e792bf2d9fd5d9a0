"""Shared fixtures of the Python package's tests (tests/python/meson.build runs each file
with pytest and sets these variables): the build's `hoplite` program, the forklift's
plug-in, the source tree and the shared Hopsan models."""
import os

import pytest

ROOT = os.environ.get("HOPLITE_ROOT", os.path.abspath(os.path.join(os.path.dirname(__file__),
                                                                   "..", "..")))
CLI = os.environ.get("HOPLITE_CLI", os.path.join(ROOT, "build", "tools", "hoplite"))
PLUGIN = os.environ.get("HOPLITE_PLUGIN", os.path.join(ROOT, "build", "examples", "plugins",
                                                       "libpump_logic.so"))
SHARED = os.path.normpath(os.path.join(ROOT, "..", "shared", "hopsan-validation"))
EXAMPLES = os.path.join(ROOT, "examples")
STEP = os.path.join(EXAMPLES, "step-response", "model.xml")
# the sanitizer build runs these under AddressSanitizer (LD_PRELOAD): no timing there
SANITIZED = os.environ.get("HOPLITE_SANITIZED") == "1"


@pytest.fixture
def step_model():
    import hoplite
    return hoplite.load(STEP)
