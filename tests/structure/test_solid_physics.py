"""The solid against closed forms and invariants: patch test, rigid modes, cantilever, symmetry, STEP = STL."""

import math

import numpy as np
import pytest
import scipy.sparse

from structure import Box, Clamp, Geometry, Material, MeshOptions, SolidPart, mesh_geometry, solid_model, stiffness_at
from structure.fem import assemble

MAT = Material(E_MPa=70_000.0, poisson=0.33, density_t_per_mm3=2.7e-9)


def test_patch_test_linear_fields_have_no_interior_force_and_exact_energy():
    """K u = 0 at interior DOFs for any linear field on an irregular mesh, and u K u = V sigma:eps."""
    mesh = mesh_geometry(Geometry(boxes=(Box((0, 0, 0), (20, 10, 6)),)), MeshOptions(size_mm=3.0))
    asm = assemble(mesh.points, mesh.tets, MAT, mass=False)
    x = asm.basis.doflocs.T                                   # (N, 3) P2 node positions
    A = np.array([[1e-3, 2e-4, -3e-4], [5e-4, -2e-3, 1e-4], [0.0, 3e-4, 1.5e-3]])
    u = (x @ A.T).reshape(-1)                                 # DOF 3 node + component
    f = asm.K @ u
    boundary = asm.basis.get_dofs().all()
    interior = np.setdiff1d(np.arange(asm.basis.N), boundary)
    scale = np.abs(f).max()
    assert np.abs(f.reshape(-1, 3)[interior]).max() < 1e-9 * scale
    eps = 0.5 * (A + A.T)
    lam, mu = MAT.lame
    energy_density = lam * np.trace(eps) ** 2 + 2 * mu * np.sum(eps * eps)
    assert u @ f == pytest.approx(energy_density * 20 * 10 * 6, rel=1e-10)


def test_six_zero_energy_modes_of_the_unclamped_part():
    part = SolidPart(geometry=Geometry(boxes=(Box((0, 0, 0), (40, 20, 4)),)), material=MAT,
                     mesh=MeshOptions(size_mm=4.0))
    model = solid_model(part, require_clamps=False)
    modes = model.modes(8, shift=-(2 * math.pi * 100.0) ** 2)
    f = np.abs(modes.natural_frequency_Hz)
    assert np.all(f[:6] < 1e-3 * f[6]), f
    assert f[6] > 1000.0     # the first elastic mode of a 40 x 20 x 4 mm aluminium plate is kHz


def _cantilever(size_mm):
    L, b, h = 100.0, 10.0, 10.0
    part = SolidPart(geometry=Geometry(boxes=(Box((0, 0, 0), (L, b, h)),)), material=MAT,
                     clamps=(Clamp(plane="x", at_mm=0.0),), mesh=MeshOptions(size_mm=size_mm))
    return part, L, b, h


def _cantilever_closed_form(L_load, b, h):
    I = b * h**3 / 12
    G = MAT.E_MPa / (2 * (1 + MAT.poisson))
    return L_load**3 / (3 * MAT.E_MPa * I) + L_load / (5 / 6 * G * b * h)   # Timoshenko, kappa = 5/6


def test_cantilever_matches_timoshenko_closed_form():
    """1 N on a 4 x 4 mm patch of the top face 2 mm from the tip, read on the bottom face under it.

    Tolerance 3 %: the closed form has neither the clamp face's warping restraint (a few
    (h/L)^2) nor the local bending of the loaded section; the mesh (size 2.5 mm, 4 P2
    elements through the depth) adds < 0.5 %.
    """
    part, L, b, h = _cantilever(2.5)
    k, _ = stiffness_at(part, [[L - 2.0, b / 2, h]], read="back", patch_mm=4.0)
    expected = 1.0 / _cantilever_closed_form(L - 2.0, b, h)
    assert k[0] == pytest.approx(expected, rel=0.03)


@pytest.mark.slow
def test_mesh_convergence_order_of_the_cantilever():
    """Tip compliance error vs the finest of four meshes falls at order >= 1.5 in h (P2: 2 or more)."""
    sizes = [10.0, 5.0, 2.5, 1.25]
    c = []
    for s in sizes:
        part, L, b, h = _cantilever(s)
        k, _ = stiffness_at(part, [[L - 2.0, b / 2, h]], read="back", patch_mm=4.0)
        c.append(1.0 / k[0])
    err = np.abs(np.array(c[:-1]) - c[-1])
    order = np.log(err[0] / err[1]) / np.log(2.0)
    assert order >= 1.5, (c, order)


@pytest.mark.slow
def test_mirror_symmetry_of_a_symmetric_part():
    """A wall clamped at its bottom is symmetric about x = -50: k(-50 - a) = k(-50 + a).

    The mesh is unstructured, hence not symmetric itself: tolerance 2 % (the refinement at
    both points makes the two local meshes alike).
    """
    pts = [[-20.0, -5.0, 4.0], [-80.0, -5.0, 4.0]]
    part = SolidPart(geometry=Geometry(boxes=(Box((-100, -40, 0), (0, 0, 4)),)), material=MAT,
                     clamps=(Clamp(plane="y", at_mm=-40.0),),
                     mesh=MeshOptions(refine_points_mm=tuple(map(tuple, pts)), refine_size_mm=1.5))
    k, _ = stiffness_at(part, pts)
    assert k[0] == pytest.approx(k[1], rel=0.02)


def test_load_linearity_and_reciprocity():
    """Maxwell-Betti: the displacement at B under the patch at A equals that at A under B (read = patch)."""
    part = SolidPart(geometry=Geometry(boxes=(Box((-60, -30, 0), (0, 0, 3)),)), material=MAT,
                     clamps=(Clamp(plane="y", at_mm=-30.0),), mesh=MeshOptions(size_mm=3.0))
    model = solid_model(part)
    F, _, _ = model.load_cases([[-15.0, -5.0, 3.0], [-45.0, -10.0, 3.0]], read="patch")
    U = model.solve(F)
    F = F.toarray()
    assert F[:, 0] @ U[:, 1] == pytest.approx(F[:, 1] @ U[:, 0], rel=1e-8)
    assert np.allclose(model.solve(2.5 * F[:, :1]), 2.5 * U[:, :1], rtol=1e-10, atol=1e-14)


def test_blocked_solves_match_one_dense_solve():
    """The batched map (sparse loads, dense blocks, forward-only for read=patch) gives exactly
    diag(R^T K^-1 F) of one dense solve, for blocks smaller than the number of points."""
    from structure.fem import Solver, available_solvers

    part = SolidPart(geometry=Geometry(boxes=(Box((-60, -30, 0), (0, 0, 3)),)), material=MAT,
                     clamps=(Clamp(plane="y", at_mm=-30.0),), mesh=MeshOptions(size_mm=3.0))
    model = solid_model(part)
    pts = [[-15.0, -5.0, 3.0], [-45.0, -10.0, 3.0], [-30.0, -20.0, 3.0]]
    for read in ("patch", "front"):
        F, R, _ = model.load_cases(pts, read=read)
        U = model.solve(F)
        ref = np.einsum("ij,ij->j", R.toarray(), U)
        solver = Solver(model.K, available_solvers()[0])   # PARDISO here (forward-only for read=patch)
        solver.block_size = lambda: 2                         # two blocks for three points
        got = solver.solve_blocks(F, None if read == "patch" else R)
        np.testing.assert_allclose(got, ref, rtol=1e-9)


@pytest.mark.slow
def test_step_and_stl_of_the_same_part_give_the_same_map(tmp_path):
    """The parametric L-profile written as STEP and as STL, read back: same stiffness within 2 %
    (two different unstructured meshes of the same solid)."""
    boxes = (Box((-60, -30, 0), (0, 0, 3)), Box((-60, -30, -15), (0, -27, 0)))
    built = Geometry(boxes=boxes)
    step, stl = tmp_path / "l.step", tmp_path / "l.stl"
    built.write(str(step))
    built.write(str(stl))
    clamps = (Clamp(plane="x", at_mm=-60.0),)
    pts = [[-10.0, -10.0, 3.0], [-25.0, -20.0, 3.0]]
    mesh = MeshOptions(size_mm=2.0)
    k_step, _ = stiffness_at(SolidPart(geometry=Geometry(file=str(step)), clamps=clamps, mesh=mesh), pts)
    k_stl, _ = stiffness_at(SolidPart(geometry=Geometry(file=str(stl)), clamps=clamps, mesh=mesh), pts)
    k_box, _ = stiffness_at(SolidPart(geometry=built, clamps=clamps, mesh=mesh), pts)
    assert np.allclose(k_step, k_box, rtol=0.02)
    assert np.allclose(k_stl, k_step, rtol=0.02)


def test_cache_returns_the_same_numbers():
    part, L, b, h = _cantilever(5.0)
    a, _ = stiffness_at(part, [[L - 2.0, b / 2, h]])
    b2, _ = stiffness_at(part, [[L - 2.0, b / 2, h]])
    assert a[0] == b2[0]
