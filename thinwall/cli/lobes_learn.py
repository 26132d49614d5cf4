"""``thinwall lobes learn --part P --x X --y Y --rpm A:B:S``: the lobes updated by the part's cuts (stability.bayes)."""

from __future__ import annotations

import math

from thinwall.cli._common import emit
from thinwall_base.errors import InvalidParameterError

__all__ = ["run_learn", "required_damping_factor"]

#: Posterior samples drawn for the band and the probability map. [-]
BAND_SAMPLES = 200


def required_damping_factor(process, prior, rpm: float, depth_mm: float, *, steps: int = 30,
                            most: float = 100.0) -> float:
    """Smallest factor on every mode's damping ratio that makes the cut (rpm, depth_mm) stable by sdm. [-]

    Stable means no depth up to ``depth_mm`` chatters (a 40-depth grid); found by bisection on the log
    of the factor in [1, ``most``] (inf: not even ``most`` suffices; 1: stable as modelled).
    """
    import numpy as np

    from stability.sdm import unstable

    zeta_cols = [j for j, name in enumerate(prior.names) if name.startswith("zeta_")]
    depths = depth_mm * np.arange(1, 41) / 40

    def stable(factor):
        theta = np.log(prior.median).copy()
        theta[zeta_cols] += math.log(factor)
        return not unstable(process, prior.dynamics(theta), [rpm], depths, steps=steps).any()

    if stable(1.0):
        return 1.0
    if not stable(most):
        return math.inf
    lo, hi = 0.0, math.log(most)
    for _ in range(14):  # to 0.03 % of the factor
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if stable(math.exp(mid)) else (mid, hi)
    return math.exp(hi)


def run_learn(args) -> int:
    import numpy as np

    from stability import bayes
    from stability.cuts import read_cuts
    from stability.lobes import stability_lobes
    from thinwall.cli.lobes import _check_outputs, _check_part_options, part_inputs, parse_rpm_range
    from thinwall_base.outputs import atomic_write_bytes

    if args.part is None:
        raise InvalidParameterError("lobes learn needs --part P (its [measurements] cuts are the data)")
    _check_part_options(args)
    outputs = _check_outputs(args)
    if args.x is None or args.y is None:
        raise InvalidParameterError("lobes learn needs the cutting point --x X --y Y [mm]")
    args.x = float(args.x)
    rpm = parse_rpm_range(args.rpm)
    got = part_inputs(args)
    from thinwall.cli.lobes import _apply_tool

    tool_inputs = _apply_tool(args, got)  # tool modes, if any, are learned like the wall's
    from thinwall.parts import resolve_part

    part = resolve_part(args.part)
    if args.cuts is not None:
        cuts = read_cuts(args.cuts)
    elif part.measurements.cuts is not None:
        cuts = read_cuts(part.measurements.cuts)
    else:
        raise InvalidParameterError(f"{args.part}: no [measurements] cuts and no --cuts FILE: nothing to learn from")
    warnings = list(got.warnings)
    radial = got.process.radial_immersion * float(got.scenario.tool.diameter_mm)
    off = np.abs(cuts.radial_depth_mm - radial) > 1e-6 * radial
    if np.any(off):
        warnings.append(f"{int(off.sum())} cut(s) at a radial depth other than the process's {radial:g} mm: "
                        "learned as if at it (one process per run)")
    far = np.isfinite(cuts.x_mm) & (np.abs(cuts.x_mm - args.x) > 1e-9)
    if np.any(far):
        warnings.append(f"{int(far.sum())} cut(s) made at another x than --x {args.x:g} mm: learned as if there")
    # cuts.csv says nothing of the head: the cuts are the unsupported wall's unless --supported-cuts
    # (a part's [support] head would otherwise make the thesis's unsupported cut a supported one)
    if args.supported_cuts and got.supported is None:
        raise InvalidParameterError("--supported-cuts: no support head (give --support-stiffness, or a part whose "
                                    "[support] names a head or a contact stiffness)")
    dyn = got.supported if args.supported_cuts else got.unsupported
    prior = bayes.prior_from_dynamics(dyn, sigmas={"zeta": args.prior_damping_sigma})
    speeds = np.unique(np.concatenate([rpm, cuts.rpm]))
    if args.steps is None:  # sdm checks at the step count the converged lobes would choose (stability.convergence)
        from stability.convergence import auto_steps

        args.steps = auto_steps(got.process, dyn, speeds)
    # the fast zero-order limits corrected to sdm (stability.bayes.sdm_correction): at the prior's centre, then
    # --refine times at the last posterior's median, sampling again each time
    centre = None
    for _ in range(1 + (0 if args.no_sdm_correction else args.refine)):
        corr = np.ones(speeds.shape) if args.no_sdm_correction else bayes.sdm_correction(
            got.process, prior, speeds, steps=args.steps, centre=centre)

        def corr_at(r, corr=corr):
            return corr[np.searchsorted(speeds, r)]
        corr_grid, corr_cuts = corr_at(rpm), corr_at(cuts.rpm)
        if centre is None:  # the prior's own band and probabilities keep the correction at its centre
            prior_grid, prior_cuts = corr_grid, corr_cuts
        post = bayes.sample_posterior(got.process, prior, cuts.rpm, cuts.axial_depth_mm, cuts.stable,
                                      steps=args.mcmc_steps, width=args.boundary_width, seed=args.seed,
                                      chatter_frequency_Hz=cuts.chatter_frequency_Hz, correction=corr_cuts)
        centre = np.median(post.samples, axis=0)
    warnings += post.warnings
    rng = np.random.default_rng(args.seed)
    pick = post.samples[rng.choice(post.samples.shape[0], size=min(BAND_SAMPLES, post.samples.shape[0]),
                                   replace=False)]
    lim_post = bayes.zoa_limits(got.process, prior, pick, rpm) * corr_grid
    lim_prior = bayes.zoa_limits(got.process, prior, prior.draw(BAND_SAMPLES, rng), rpm) * prior_grid
    q_post = np.quantile(np.where(np.isfinite(lim_post), lim_post, 1e12), [0.05, 0.5, 0.95], axis=0)
    q_prior = np.quantile(np.where(np.isfinite(lim_prior), lim_prior, 1e12), [0.05, 0.5, 0.95], axis=0)
    # what each cut says: its probability of stability under the prior and the posterior
    # the model's own limit at each cut: sdm at the prior's centre (the fast one corrected there is the same)
    model_check = stability_lobes(got.process, prior.dynamics(np.log(prior.median)), cuts.rpm, method="sdm",
                                  n_depths=60, steps=args.steps)
    at_cuts_prior = np.where(np.isinf(model_check.depth_limit_mm), model_check.depth_max_mm,
                             model_check.depth_limit_mm)
    p_prior = bayes.stability_probability(bayes.zoa_limits(got.process, prior, prior.draw(BAND_SAMPLES, rng),
                                                           cuts.rpm) * prior_cuts, cuts.axial_depth_mm,
                                          args.boundary_width)
    p_post = bayes.stability_probability(bayes.zoa_limits(got.process, prior, pick, cuts.rpm) * corr_cuts,
                                         cuts.axial_depth_mm, args.boundary_width)
    cut_records = []
    for i, rec in enumerate(cuts.records()):
        pp, qq = float(np.diag(p_prior)[i]), float(np.diag(p_post)[i])
        # the model's own prediction (its centre) against the verdict; the prior probability says how firmly
        limit_i = float(at_cuts_prior[i])
        contradicted = bool(cuts.stable[i] == (rec["axial_depth_mm"] >= limit_i))
        factor = (required_damping_factor(got.process, prior, rec["rpm"], rec["axial_depth_mm"], steps=args.steps)
                  if cuts.stable[i] else None)
        rec |= {"model_limit_mm": float(at_cuts_prior[i]), "p_stable_prior": pp, "p_stable_posterior": qq,
                "contradicts_model": bool(contradicted),
                "damping_factor_required": factor if factor is None or math.isfinite(factor) else None}
        cut_records.append(rec)
        if contradicted:
            warnings.append(f"cut {rec['rpm']:g} rpm, {rec['axial_depth_mm']:g} mm was {rec['result']} but the model "
                            f"predicts a limit of {at_cuts_prior[i]:.3g} mm there (P(stable) = {pp:.2f} under the "
                            "prior): the cut contradicts the model")
    median = np.median(post.samples, axis=0)
    check_rpm = np.unique(cuts.rpm)
    check = stability_lobes(got.process, prior.dynamics(median), check_rpm, method="sdm",
                            depth_max_mm=max(4 * float(np.max(cuts.axial_depth_mm)), 1.0), n_depths=80,
                            steps=args.steps)
    fast_median = bayes.zoa_limits(got.process, prior, median[None], check_rpm)[0] * corr_at(check_rpm)
    off = np.isfinite(check.depth_limit_mm) & (np.abs(fast_median / check.depth_limit_mm - 1) > 0.2)
    if np.any(off):
        warnings.append(f"at {int(off.sum())} cut speed(s) the corrected fast limit of the posterior median "
                        "differs from its sdm limit by more than 20 %: the correction does not carry over there")
    records = [{"rpm": float(r), "depth_limit_median_mm": float(q_post[1, j]),
                "depth_limit_5_mm": float(q_post[0, j]), "depth_limit_95_mm": float(q_post[2, j]),
                "prior_depth_limit_median_mm": float(q_prior[1, j]), "prior_depth_limit_5_mm": float(q_prior[0, j]),
                "prior_depth_limit_95_mm": float(q_prior[2, j])} for j, r in enumerate(rpm)]
    inputs = {"part": args.part, "point": {"x_mm": args.x, "y_mm": float(args.y)}, "rpm": args.rpm,
              "cuts": cuts.source, "likelihood": f"logistic in (limit - depth) / ({args.boundary_width:g} limit), "
              "zero-order limits; measured chatter frequencies: normal, 3 % about the zero-order one", "boundary_width": args.boundary_width, "sampler": "emcee EnsembleSampler",
              "walkers": post.walkers, "steps": post.steps, "seed": args.seed, "process": got.process.as_dict(),
              "prior_sigmas_log": dict(zip(prior.names, prior.sigma.tolist())), **tool_inputs,
              "sdm_correction": None if args.no_sdm_correction else
              {"what": "fast zero-order limits x (sdm / zoa at the prior's centre), per speed",
               "at_cuts": corr_cuts.tolist(), "refinements": args.refine},
              "position": "every cut is taken at the cutting point --x/--y (one wall point per run)"}
    payload = {"results": records, "warnings": warnings, "inputs": inputs, "parameters": post.summary(),
               "cuts": cut_records, "acceptance": post.acceptance, "autocorr_steps": post.autocorr_steps,
               "sdm_check": [{"rpm": float(r), "sdm_depth_limit_mm": float(d) if np.isfinite(d) else None,
                              "fast_depth_limit_mm": float(f), "kind": str(k)}
                             for r, d, f, k in zip(check.rpm, check.depth_limit_mm, fast_median, check.kind)]}
    if args.png:
        from reports.figures_stability import stability_probability_png

        depth_top = float(min(np.nanmax(q_post[2]) * 1.2, got.plausible_depth_mm))
        depths = np.linspace(0, depth_top, 120)[1:]
        prob = bayes.stability_probability(lim_post, depths, args.boundary_width)
        atomic_write_bytes(args.png, stability_probability_png(
            rpm, depths, prob, q_post, q_prior, cuts, title=f"lobes learned from {len(cuts)} cut(s), {args.part}"),
            force=args.force)
    lines = [f"lobes learned from {len(cuts)} cut(s) at ({args.x:g}, {float(args.y):g}) mm, {prior.ndim} parameters, "
             f"emcee {post.walkers} walkers x {post.steps} steps (acceptance {post.acceptance:.2f})"]
    for rec in post.summary():
        lines.append(f"  {rec['name']}: prior {rec['prior_median']:.4g} [{rec['prior_90'][0]:.3g}, "
                     f"{rec['prior_90'][1]:.3g}] -> posterior {rec['posterior_median']:.4g} "
                     f"[{rec['posterior_90'][0]:.3g}, {rec['posterior_90'][1]:.3g}]")
    for rec in cut_records:
        text = (f"cut {rec['rpm']:g} rpm, {rec['axial_depth_mm']:g} mm, {rec['result']}: model limit "
                f"{rec['model_limit_mm']:.3g} mm, P(stable) prior {rec['p_stable_prior']:.2f} -> posterior "
                f"{rec['p_stable_posterior']:.2f}")
        if rec["damping_factor_required"] is not None:
            text += f"; sdm: stable with {rec['damping_factor_required']:.3g} x the model's damping"
        lines.append(text)
    for rec in payload["sdm_check"]:
        if rec["sdm_depth_limit_mm"] is not None:
            lines.append(f"posterior median checked by sdm at {rec['rpm']:g} rpm: {rec['sdm_depth_limit_mm']:.3g} mm "
                         f"({rec['kind']}; fast corrected {rec['fast_depth_limit_mm']:.3g} mm)")
    lowest = int(np.argmin(q_post[1]))
    lines.append(f"posterior lowest limit {q_post[1, lowest]:.3g} mm at {rpm[lowest]:g} rpm "
                 f"(90 % band {q_post[0, lowest]:.3g}-{q_post[2, lowest]:.3g} mm; prior median there "
                 f"{q_prior[1, lowest]:.3g} mm)")
    lines += [f"warning: {w}" for w in warnings]
    lines += [f"wrote {p}" for p in outputs]
    emit(args, payload, "\n".join(lines))
    return 0
