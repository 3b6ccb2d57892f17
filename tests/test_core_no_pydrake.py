"""``import drake_admittance.core`` must not import pydrake (SPEC §2): usable in any 1 kHz loop."""

from __future__ import annotations

import subprocess
import sys

CODE = """
import sys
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


def test_the_check_itself_detects_pydrake():
    """The same probe sees pydrake once the systems are imported, so the test above can fail."""
    code = CODE.replace(
        "import drake_admittance, drake_admittance.core", "import drake_admittance.systems"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True
    )
    assert out.stdout.split()[0] == "True", out.stdout
