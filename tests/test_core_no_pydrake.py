"""``import drake_admittance.core`` must not import pydrake (docs/design.md §Controller blocks):
usable in any 1 kHz loop."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

CODE = """
import sys

import pytest
import drake_admittance, drake_admittance.core
from drake_admittance.core import admittance_step, tank_step, detection_index, adapter_step
loaded = sorted(m for m in sys.modules if m == 'pydrake' or m.startswith('pydrake.'))
print('pydrake' in sys.modules, loaded)
"""


def test_core_imports_without_pydrake():
    out = subprocess.run(
        [sys.executable, "-c", CODE], capture_output=True, text=True, timeout=120, check=True
    )
    assert out.stdout.split()[0] == "False", out.stdout


@pytest.mark.slow
def test_the_check_itself_detects_pydrake():
    """The same probe sees pydrake once the systems are imported, so the test above can fail."""
    code = CODE.replace(
        "import drake_admittance, drake_admittance.core", "import drake_admittance.systems"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True
    )
    assert out.stdout.split()[0] == "True", out.stdout


def test_core_benchmark_runs_without_pydrake():
    """``drake_admittance.benchmarks`` (reused by the CLI's ``bench``) is pure numpy too."""
    code = (
        "import sys, json\n"
        "from drake_admittance.benchmarks import measure_core_tick, format_table\n"
        "r = measure_core_tick(300, warmup=50)\n"
        "format_table(r)\n"
        "print(json.dumps({'pydrake': 'pydrake' in sys.modules, **r}))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True
    )
    result = json.loads(out.stdout)
    assert result["pydrake"] is False
    assert result["n_ticks"] == 300
    for case, detections in (("detection_every_tick", 300), ("no_detection", 0)):
        r = result[case]
        assert r["detections"] == detections
        assert 0 < r["min_us"] and r["median_us"] < 1000.0  # well inside one 1 ms period
