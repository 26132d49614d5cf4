"""Issue 11 item 5: the fit's 95 % intervals cover, and what biases them with runout.

The recordings are those of ``benchmarks/fit_coverage.py`` (the shipped example's cut and
measurement effects: 3 um runout, white noise, random offset and drift per channel, air
cutting, entry and exit, random start angle; automatic window and baseline).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from forcecoef.model import CuttingCoefficients, Tool, cutting_forces

ROOT = Path(__file__).resolve().parents[2]


def _benchmark():
    spec = importlib.util.spec_from_file_location("fit_coverage", ROOT / "benchmarks" / "fit_coverage.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def coverage(rpm, noise_N, seeds):
    bench = _benchmark()
    ex = bench._example()
    coefficients = ex._coefficients()[0][rpm]
    inside = np.array([bench.one_seed(ex, coefficients, rpm, seed, noise_N) for seed in seeds])
    return inside.mean()


@pytest.mark.parametrize("rpm", [1300, 4300])
def test_intervals_cover_on_realistic_recordings(rpm):
    """At least 90 % of the 6 x 15 true coefficients inside their 95 % intervals.

    15 seeds (0-14) per speed at the example's 0.3 N noise, where the runout bias is
    largest relative to the intervals; measured 96.2 % (1300 rpm) and 98.8 % (4300 rpm)
    over 100 seeds. Tolerance: the issue's 90 %; for a true coverage of 95 % the fraction of 90
    would fall below 90 % with probability ~4 % if the coefficients were independent (they
    are correlated within a seed, so this is a rough guide; the slow test uses 100 seeds).
    """
    assert coverage(rpm, 0.3, range(15)) >= 0.90


@pytest.mark.slow
@pytest.mark.parametrize("rpm", [1300, 2300, 3300, 4300])
@pytest.mark.parametrize("noise_N", [0.3, 3.0])
def test_intervals_cover_over_100_seeds(rpm, noise_N):
    """At least 90 % of the 6 x 100 true coefficients inside their 95 % intervals (seeds 0-99)."""
    assert coverage(rpm, noise_N, range(100)) >= 0.90


def _slot_means(coefficients, runout_mm):
    """Exact mean force of a steady 2 mm slot (3600 angles of one revolution) per feed. [N]"""
    tool = Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0, runout_mm=runout_mm,
                runout_angle_deg=40.0)
    phi = np.linspace(0.0, 2 * np.pi, 3600, endpoint=False)
    feeds = np.array([0.05, 0.1, 0.15, 0.2])
    means = []
    for c in feeds:
        fx, fy, fz, _ = cutting_forces(phi, tool=tool, coefficients=coefficients, feed_mm_per_tooth=c,
                                       axial_depth_mm=2.0, radial_depth_mm=12.0, milling="up")
        means.append([fx.mean(), fy.mean(), fz.mean()])
    return feeds, np.array(means)


def _residual(feeds, means, *columns):
    X = np.column_stack([np.ones_like(feeds), feeds, *columns])
    beta, *_ = np.linalg.lstsq(X, means, rcond=None)
    return np.abs(means - X @ beta).max()


def test_runout_bias_is_the_lost_contact_of_the_edge_force():
    # The targeted experiment behind the misses at low noise: without runout the whole-
    # revolution means of a slot are exactly linear in feed (so the averaging over whole
    # revolutions is exact, not the cause); with 3 um they are not, by ~0.025 N, because a
    # flute set back by runout loses contact where c sin(phi) < its set-back (arc ~ delta/c):
    # its edge force (and, to second order, its cutting force) there is lost, a 1/c term.
    # Adding 1/c to the line removes ~95 % of the misfit; with the edge coefficients zero
    # the misfit is ~8x smaller (the edge force causes most of it).
    k = CuttingCoefficients(ktc=834.0, krc=103.67, kac=136.24, kte=21.78, kre=29.8, kae=1.06)
    feeds, plain = _slot_means(k, 0.0)
    assert _residual(feeds, plain) < 1e-9 * np.abs(plain).max()
    feeds, runout = _slot_means(k, 0.003)
    line = _residual(feeds, runout)
    assert 0.01 < line < 0.05
    assert _residual(feeds, runout, 1.0 / feeds) < 0.1 * line
    no_edge = CuttingCoefficients(ktc=k.ktc, krc=k.krc, kac=k.kac, kte=0.0, kre=0.0, kae=0.0)
    feeds, cutting_only = _slot_means(no_edge, 0.003)
    assert _residual(feeds, cutting_only) < 0.2 * line
