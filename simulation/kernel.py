"""One stretch of the pass, step by step: the regenerative chip, the forces and the exact modal update.

Two implementations of one algorithm (the tests hold them to 1e-9 of each other):

* :func:`run_segment_numpy`: a Python loop over time steps, each step vectorised
  over flutes x discs with NumPy (the delay recursion cannot be vectorised in time);
* :func:`run_segment_numba`: the same loop compiled with numba (``benchmarks/simulation_pass.py``
  measures both; the compiled kernel is the default because it pays by about two orders of magnitude).

Per step i (length dt, rotation omega dt = 2 pi / bins):

1. wall displacement w_d and velocity at every disc from the modal state; the chip is
   sampled at mid-step, w_d + v_d dt / 2, at the mid-step angle
   phi_jd = omega (i + 1/2) dt + theta_j - lag_d, taken from the element's integer angle bin
   (b + 1/2) dphi + (the disc's lag rounded to bins minus its lag), so it repeats exactly;
2. regenerative chip (Schmitz & Smith's surface memory): u = c_j sin(phi) + w cos(phi) - s[bin],
   with s[bin] what the last flute left at that angle bin (in the moving tool frame); the edge
   chip h = u sin(kappa) + rho_j; an element inside the arc with h <= 0 has left the cut: it cuts
   nothing, and the material it did not take waits for the next flute (s[bin] -= c_j sin(phi));
3. element forces from the affine tables (``simulation.cutter``), summed over flutes per disc,
   and the modal force sum_d phi_d F_d (F_d the normal force on the tool = on the wall along w);
4. the support head: F = k_s (w_s + p) + c_s w_s'; in contact (F >= 0, or always if bilateral) the
   state moves with the coupled system's exact transition, out of contact with the free wall's;
5. the exact zero-order-hold update x <- Phi x + Gamma Q;
6. a disc whose flute passes the generation angle during the step records the surface left,
   w at that instant (cubic Hermite in w and w' between the step's ends) minus the flute's runout radius.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["run_segment_numpy", "run_segment_numba", "ENGINES", "numba_available"]

TWO_PI = 2.0 * math.pi
ENGINES = ("numba", "numpy")


def _hermite(w0, v0, w1, v1, tau, h):
    t2, t3 = tau * tau, tau * tau * tau
    return ((2 * t3 - 3 * t2 + 1) * w0 + (t3 - 2 * t2 + tau) * h * v0 + (-2 * t3 + 3 * t2) * w1
            + (t3 - t2) * h * v1)


def run_segment_numpy(i_start, n_steps, dt, omega, nb, phi_f, gam_f, phi_c, gam_c, shapes0, dshapes, shape_s, k_s, c_s,
                      push, unilateral, supported, lag_rad, lag_bins, flute_rad, flute_bins, feed, rho, roff,
                      mid_sin_k, at, al, bt, bl, start, exit_, gen_angle, dref, limit_mm, x, surf, gen_count,
                      out_fy, out_fx, out_fs, out_wref, out_ws, out_contact, out_lost, out_engaged,
                      gen_w, gen_t, gen_flute):
    """Advance ``n_steps`` from global step ``i_start``; returns the step that diverged or -1 (module doc)."""
    n = shapes0.shape[1]
    n_discs = shapes0.shape[0]
    base = (flute_bins[:, None] - lag_bins[None, :]) % nb          # (J, D) angle bin at i = 0
    dphi = omega * dt
    # each element's angle from its integer bin, so that it repeats exactly every revolution (a float
    # angle that drifts across the arc's start would let a bin with a stale surface into the cut)
    offset = np.broadcast_to((lag_bins * dphi - lag_rad)[None, :], base.shape)
    # the bin whose step carries the flute across the generation angle, per disc
    gen_bin = np.floor((gen_angle - offset[0]) / dphi).astype(np.int64) % nb
    disc_index = np.broadcast_to(np.arange(n_discs)[None, :], base.shape)
    for i in range(i_start, i_start + n_steps):
        shapes = shapes0 + (i - i_start) * dshapes   # linear along the segment: no jumps between segments
        q, qd = x[:n], x[n:]
        w = shapes @ q
        v = shapes @ qd
        wm = w + 0.5 * dt * v
        b = (base + i) % nb
        phi = np.mod((b + 0.5) * dphi + offset, TWO_PI)
        inside = (phi > start) & (phi <= exit_)
        s, c = np.sin(phi), np.cos(phi)
        met = surf[disc_index, b]
        normal = wm[None, :] * c
        u = feed[:, None] * s + normal - met
        cutting = inside & (u * mid_sin_k[None, :] + rho[:, None] > 0.0)
        ft = at[None, :] * u + bt
        lat = al[None, :] * u + bl
        fy = np.where(cutting, ft * s - lat * c, 0.0)
        fx = np.where(cutting, -ft * c - lat * s, 0.0)
        surf[disc_index, b] = np.where(cutting, normal, np.where(inside, met - feed[:, None] * s, met))
        force_d = fy.sum(axis=0)
        modal = shapes.T @ force_d
        ws, vs = float(shape_s @ q), float(shape_s @ qd)
        contact = False
        fs = 0.0
        if supported:
            f_lin = k_s * (ws + push) + c_s * vs
            contact = (not unilateral) or f_lin >= 0.0
            fs = f_lin if contact else 0.0
        phi_m, gam_m = (phi_c, gam_c) if contact else (phi_f, gam_f)
        x[:] = phi_m @ x + gam_m @ (modal - shape_s * (k_s * push) if contact else modal)
        out_fy[i], out_fx[i], out_fs[i] = fy.sum(), fx.sum(), fs
        out_wref[i], out_ws[i], out_contact[i] = w[dref], ws, contact
        out_lost[i], out_engaged[i] = np.count_nonzero(inside & ~cutting), np.count_nonzero(inside)
        if not (abs(w[dref]) <= limit_mm):
            return i
        # surface generation during this step
        ahead = gen_angle - (b * dphi + offset)       # the step starts short of the generation angle by this
        jj, dd = np.nonzero(b == gen_bin[None, :])
        if jj.size:
            shapes_end = shapes + dshapes
            w1 = shapes_end[dd] @ x[:n]
            v1 = shapes_end[dd] @ x[n:]
            tau = ahead[jj, dd] / dphi
            value = _hermite(w[dd], v[dd], w1, v1, tau, dt) - roff[jj]
            for k in range(jj.size):  # a handful per step: a disc generates once per tooth
                d = dd[k]
                m = gen_count[d]
                if m < gen_w.shape[1]:
                    gen_w[d, m], gen_t[d, m], gen_flute[d, m] = value[k], (i + tau[k]) * dt, jj[k]
                    gen_count[d] = m + 1
    return -1


_NUMBA_KERNEL = None


def numba_available() -> bool:
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def _compile():
    import numba

    @numba.njit(cache=True, fastmath=False)
    def kernel(i_start, n_steps, dt, omega, nb, phi_f, gam_f, phi_c, gam_c, shapes0, dshapes, shape_s, k_s, c_s, push,
               unilateral, supported, lag_rad, lag_bins, flute_rad, flute_bins, feed, rho, roff, mid_sin_k, at,
               al, bt, bl, start, exit_, gen_angle, dref, limit_mm, x, surf, gen_count, out_fy, out_fx,
               out_fs, out_wref, out_ws, out_contact, out_lost, out_engaged, gen_w, gen_t, gen_flute):
        n = shapes0.shape[1]
        n_discs = shapes0.shape[0]
        n_flutes = flute_rad.shape[0]
        m2 = 2 * n
        shapes = shapes0.copy()
        moving = False
        for d in range(n_discs):
            for r in range(n):
                if dshapes[d, r] != 0.0:
                    moving = True
        w = np.empty(n_discs)
        v = np.empty(n_discs)
        force_d = np.empty(n_discs)
        modal = np.empty(n)
        xn = np.empty(m2)
        dphi = omega * dt
        offset = np.empty(n_discs)
        gen_bin = np.empty(n_discs, dtype=np.int64)
        for d in range(n_discs):
            offset[d] = lag_bins[d] * dphi - lag_rad[d]
            g = int(math.floor((gen_angle - offset[d]) / dphi)) % nb
            gen_bin[d] = g + nb if g < 0 else g
        base = np.empty((n_flutes, n_discs), dtype=np.int64)
        for j in range(n_flutes):
            for d in range(n_discs):
                bb0 = (flute_bins[j] - lag_bins[d] + i_start) % nb
                base[j, d] = bb0 + nb if bb0 < 0 else bb0
        for i in range(i_start, i_start + n_steps):
            step = i - i_start
            if moving:
                for d in range(n_discs):
                    for r in range(n):
                        shapes[d, r] = shapes0[d, r] + step * dshapes[d, r]
            for d in range(n_discs):
                a = 0.0
                bb = 0.0
                for r in range(n):
                    a += shapes[d, r] * x[r]
                    bb += shapes[d, r] * x[n + r]
                w[d] = a
                v[d] = bb
                force_d[d] = 0.0
            fy_sum = 0.0
            fx_sum = 0.0
            lost = 0
            engaged = 0
            for j in range(n_flutes):
                for d in range(n_discs):
                    b = base[j, d] + step
                    b = b % nb
                    # no wrap needed: the angle lies in [-dphi/2, 2 pi + dphi/2) and the arc in (0, pi]
                    phi = (b + 0.5) * dphi + offset[d]
                    if phi > start and phi <= exit_:
                        engaged += 1
                        s = math.sin(phi)
                        c = math.cos(phi)
                        met = surf[d, b]
                        normal = (w[d] + 0.5 * dt * v[d]) * c
                        u = feed[j] * s + normal - met
                        if u * mid_sin_k[d] + rho[j] > 0.0:
                            ft = at[d] * u + bt[j, d]
                            lat = al[d] * u + bl[j, d]
                            fy = ft * s - lat * c
                            force_d[d] += fy
                            fy_sum += fy
                            fx_sum += -ft * c - lat * s
                            surf[d, b] = normal
                        else:
                            lost += 1
                            surf[d, b] = met - feed[j] * s
            for r in range(n):
                a = 0.0
                for d in range(n_discs):
                    a += shapes[d, r] * force_d[d]
                modal[r] = a
            ws = 0.0
            vs = 0.0
            for r in range(n):
                ws += shape_s[r] * x[r]
                vs += shape_s[r] * x[n + r]
            contact = False
            fs = 0.0
            if supported:
                f_lin = k_s * (ws + push) + c_s * vs
                contact = (not unilateral) or f_lin >= 0.0
                if contact:
                    fs = f_lin
            # one update, with the coupled system's matrices in contact and the free wall's out of it
            if contact:
                for r in range(n):
                    modal[r] -= shape_s[r] * (k_s * push)
                trans, drive = phi_c, gam_c
            else:
                trans, drive = phi_f, gam_f
            for a_ in range(m2):
                acc = 0.0
                for b_ in range(m2):
                    acc += trans[a_, b_] * x[b_]
                for r in range(n):
                    acc += drive[a_, r] * modal[r]
                xn[a_] = acc
            for a_ in range(m2):
                x[a_] = xn[a_]
            out_fy[i] = fy_sum
            out_fx[i] = fx_sum
            out_fs[i] = fs
            out_wref[i] = w[dref]
            out_ws[i] = ws
            out_contact[i] = contact
            out_lost[i] = lost
            out_engaged[i] = engaged
            if not (abs(w[dref]) <= limit_mm):
                return i
            for j in range(n_flutes):
                for d in range(n_discs):
                    b = (base[j, d] + step) % nb
                    if b == gen_bin[d]:
                        ahead = gen_angle - (b * dphi + offset[d])
                        w1 = 0.0
                        v1 = 0.0
                        for r in range(n):
                            w1 += (shapes[d, r] + dshapes[d, r]) * x[r]
                            v1 += (shapes[d, r] + dshapes[d, r]) * x[n + r]
                        tau = ahead / dphi
                        t2 = tau * tau
                        t3 = t2 * tau
                        value = ((2 * t3 - 3 * t2 + 1) * w[d] + (t3 - 2 * t2 + tau) * dt * v[d]
                                 + (-2 * t3 + 3 * t2) * w1 + (t3 - t2) * dt * v1) - roff[j]
                        m = gen_count[d]
                        if m < gen_w.shape[1]:
                            gen_w[d, m] = value
                            gen_t[d, m] = (i + tau) * dt
                            gen_flute[d, m] = j
                            gen_count[d] = m + 1
        return -1

    return kernel


def run_segment_numba(*args):
    """:func:`run_segment_numpy` compiled with numba (same arguments, same results)."""
    global _NUMBA_KERNEL
    if _NUMBA_KERNEL is None:
        _NUMBA_KERNEL = _compile()
    return _NUMBA_KERNEL(*args)
