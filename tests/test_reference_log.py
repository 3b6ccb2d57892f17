"""The closed loop's behaviour, pinned: fig2's first seconds must reproduce the stored
reference log (every array) within a tolerance no CPU change can break.

**The tolerance, measured.** The same run differs in its last bits between CPUs (their SIMD
and BLAS paths): against the stored file, written on another machine, every float array
differs from row 3 on by at most 2.5e-11 (``ee_acceleration``, of 11.7 m/s²). On one machine,
forcing numpy's scalar paths (``NPY_DISABLE_CPU_FEATURES="AVX2 FMA3 F16C AVX VPCLMULQDQ VAES
X86_V3"``) and other OpenBLAS kernels (``OPENBLAS_CORETYPE=Prescott``, ``Sandybridge``, ``Zen``)
moved each array by at most 2.6e-12 of its largest magnitude (``ee_acceleration`` 3.0e-11,
``tau`` 3.1e-11 N·m, ``inertia`` 6.7e-14 kg). So each float array may differ from the stored
one by :data:`REFERENCE_TOLERANCE` (1e-9) of its largest magnitude, 380× that spread;
integer arrays must match exactly (a flipped ``detected`` flag, stored as 0.0/1.0, differs by
its whole scale). A 1e-6 change of one
constant moves fig2 by 1.3e-6 (``nominal_damping``) to 1.9e-4 (``forgetting_factor``) of an
array's scale, and fails (tested below).

The bit-for-bit comparison stays for refactors on one machine, opt-in:
``DRAKE_ADMITTANCE_BIT_FOR_BIT=1 python -m pytest tests/test_reference_log.py`` (after
regenerating the reference on that machine). A change that means to alter behaviour
regenerates the reference on purpose with ``python tests/make_reference.py`` and says so in
its commit message.
"""

import os
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from conftest import fig2_run  # noqa: E402
from make_reference import REFERENCE_DURATION, REFERENCE_PATH, reference_scenario  # noqa: E402

#: a float array may differ from the reference by this fraction of its largest magnitude [-]
REFERENCE_TOLERANCE = 1e-9


def reference_differences(arrays: dict, stored, tolerance: float = REFERENCE_TOLERANCE) -> dict:
    """Arrays of ``arrays`` that differ from ``stored`` beyond the tolerance: name → (largest
    difference, allowed). Float arrays: ``|a − b| ≤ tolerance · max|b|``; others exactly."""
    out = {}
    for k in stored.files:
        a, b = np.asarray(arrays[k]), np.asarray(stored[k])
        if a.shape != b.shape:
            out[k] = ("shape", a.shape, b.shape)
            continue
        if not np.issubdtype(b.dtype, np.floating) or not np.issubdtype(a.dtype, np.floating):
            if np.any(a != b):
                out[k] = ("values", int(np.sum(a != b)), 0)
            continue
        diff = float(np.max(np.abs(a - b))) if b.size else 0.0
        allowed = tolerance * (float(np.max(np.abs(b))) if b.size else 0.0)
        if not diff <= allowed:  # NaN fails
            out[k] = (diff, allowed)
    return out


@pytest.mark.slow
def test_fig2_reproduces_the_stored_reference_within_its_tolerance():
    stored = np.load(REFERENCE_PATH)
    assert np.any(stored["detected"]), "the reference must cover a detection"
    assert not np.all(stored["inertia"] == stored["inertia"][0]), "and an adaptation"
    run = fig2_run(REFERENCE_DURATION)  # the run other modules share ...
    assert run.scenario == reference_scenario()  # ... is the one make_reference.py stores
    arrays = run.arrays
    assert sorted(arrays) == sorted(stored.files)
    differ = reference_differences(arrays, stored)
    assert not differ, f"arrays differ from {REFERENCE_PATH.name}: {differ}"


@pytest.mark.slow
@pytest.mark.skipif(
    os.environ.get("DRAKE_ADMITTANCE_BIT_FOR_BIT") != "1",
    reason="opt-in (DRAKE_ADMITTANCE_BIT_FOR_BIT=1): bit for bit holds on the machine that "
    "wrote the reference only",
)
def test_fig2_reproduces_the_stored_reference_bit_for_bit():
    stored = np.load(REFERENCE_PATH)
    differ = reference_differences(fig2_run(REFERENCE_DURATION).arrays, stored, tolerance=0.0)
    assert not differ, f"arrays differ from {REFERENCE_PATH.name}: {differ}"


@pytest.mark.slow
def test_a_1e_minus_6_change_of_one_constant_fails_the_comparison():
    """The tolerance is tight enough to see a real change: d(0) along x by 1e-6 of itself."""
    from drake_admittance.scenario import with_overrides
    from drake_admittance.simulation import run_scenario

    base = reference_scenario()
    d = list(base.controller.nominal_damping)
    d[3] *= 1.0 + 1e-6
    arrays = run_scenario(
        with_overrides(base, **{"controller.nominal_damping": d}), progress=False
    ).arrays
    differ = reference_differences(arrays, np.load(REFERENCE_PATH))
    assert {"reference_velocity", "wrench", "q"} <= set(differ), differ


def test_the_comparison_passes_rounding_and_fails_a_change(tmp_path):
    """:func:`reference_differences` on synthetic arrays: rounding-sized noise (1e-12 of the
    scale) passes, 1e-8 of it fails, a flipped 0/1 flag or integer fails, a NaN fails."""
    rng = np.random.default_rng(0)
    ref = {"x": rng.normal(size=(100, 6)) * 5.0, "flag": np.zeros(100), "code": np.arange(5)}
    np.savez(tmp_path / "r.npz", **ref)
    stored = np.load(tmp_path / "r.npz")
    scale = np.abs(ref["x"]).max()
    ok = dict(ref, x=ref["x"] + 1e-12 * scale * rng.uniform(-1, 1, (100, 6)))
    assert reference_differences(ok, stored) == {}
    bad = dict(ref, x=ref["x"] + 1e-8 * scale)
    assert set(reference_differences(bad, stored)) == {"x"}
    flipped = dict(ref, code=np.array([0, 1, 2, 3, 5]), flag=np.r_[1.0, np.zeros(99)])
    assert set(reference_differences(flipped, stored)) == {"code", "flag"}
    nan = dict(ref, x=np.where(np.arange(600).reshape(100, 6) == 7, np.nan, ref["x"]))
    assert set(reference_differences(nan, stored)) == {"x"}
