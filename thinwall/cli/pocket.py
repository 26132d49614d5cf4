"""``thinwall pocket``: the pocket-milling study of thesis §5.2.2 / paper D.1 on a pocketed L-profile part.

Points are given in the pockets' own coordinates: a floor point is
``--pocket N --uv U,V`` (u along x from the pocket's low-x edge, v along y,
[mm]); a side-wall point ``--pocket N --wall x0|x1|y0|y1 --sh S,H`` (s along
the wall from its low end, h up from the floor's top face, [mm]). Several
points: ``--uv '10,20;61,44'``.
"""

from __future__ import annotations

import argparse

from thinwall.cli._common import add_common_options, emit, format_table, positive_float
from thinwall_base.errors import InvalidParameterError

_DEFAULT_PART = "pocket_profile"


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "pocket", help="pocket milling of the eight-pocket L-profile: floor/wall stiffness with and without "
        "the pad, form error of AU/AS/CU against D.1, forces, cycle time",
        description=__doc__.split("\n\n")[1].replace("\n", " "))
    sub = parser.add_subparsers(dest="pocket_command", metavar="WHAT")
    sub.required = True
    show = sub.add_parser("show", help="the pockets: number, extent, open side, the 9 probe points")
    _part_options(show, solver=False)
    show.set_defaults(func=run_show)
    st = sub.add_parser("stiffness", help="static stiffness at floor or side-wall points, without and with the pad",
                        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    _part_options(st)
    st.add_argument("--pocket", type=int, required=True, help="pocket number 1..8")
    st.add_argument("--uv", metavar="U,V[;U,V...]", help="floor points in the pocket's coordinates [mm] "
                    "(default: the 9 probe points)")
    st.add_argument("--wall", choices=("x0", "x1", "y0", "y1"), help="side-wall points instead: the wall")
    st.add_argument("--sh", metavar="S,H[;S,H...]", help="side-wall points: along the wall, up from the floor [mm]")
    st.set_defaults(func=run_stiffness)
    fe = sub.add_parser("form-error", help="static floor and side-wall form error of AU, AS and CU next to D.1",
                        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    _part_options(fe)
    fe.add_argument("--pockets", default="1-8", help="pockets to compute, e.g. 1-8 or 1,4")
    _coefficient_options(fe)
    fe.set_defaults(func=run_form_error)
    fo = sub.add_parser("forces", help="mean and peak forces of the Table 5.1 cuts (corner-radius model)")
    _coefficient_options(fo)
    add_common_options(fo, force=False)
    fo.set_defaults(func=run_forces)
    lo = sub.add_parser("lobes", help="chatter limit of the 29.5 x 2 mm roughing cut on a side wall, without and "
                        "with the pad (zero-order approximation on the part's modes)",
                        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    _part_options(lo)
    lo.add_argument("--pocket", type=int, required=True, help="pocket number 1..8")
    lo.add_argument("--wall", choices=("x0", "x1", "y0", "y1"), required=True, help="the side wall")
    lo.add_argument("--sh", metavar="S,H[;S,H...]", required=True, help="points on the wall [mm]")
    lo.add_argument("--rpm", default="3000,4000,5000,6000", help="spindle speeds [rpm]")
    lo.add_argument("--modes", type=int, default=12, help="modes of the part kept")
    _coefficient_options(lo)
    lo.set_defaults(func=run_lobes)
    fr = sub.add_parser("frf", help="receptance at a floor or side-wall point from the part's modes, without and "
                        "with the pad", formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    _part_options(fr)
    fr.add_argument("--pocket", type=int, required=True, help="pocket number 1..8")
    fr.add_argument("--uv", metavar="U,V", help="the floor point in the pocket's coordinates [mm] (default: the "
                    "floor centre, probe point 5)")
    fr.add_argument("--wall", choices=("x0", "x1", "y0", "y1"), help="a side-wall point instead: the wall")
    fr.add_argument("--sh", metavar="S,H", help="the side-wall point: along the wall, up from the floor [mm]")
    fr.add_argument("--freq", default="100:3000:59", metavar="LO:HI:N", help="frequencies [Hz]")
    fr.add_argument("--modes", type=int, default=12, help="modes of the part kept")
    fr.set_defaults(func=run_frf)
    be = sub.add_parser("benchmark", help="the form-error models against measured floor and wall errors per "
                        "pocket ([pocket] measured_sle or --sle)", formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    _part_options(be)
    be.add_argument("--sle", metavar="FILE", help="measured errors CSV part,pocket,where,u_or_s_mm,v_or_h_mm,sle_mm "
                    "(default: the part's [pocket] measured_sle)")
    _coefficient_options(be)
    be.set_defaults(func=run_benchmark)
    pf = sub.add_parser("pad-fit", help="the pad's k_a and c_a from a supported tap test at a floor point (and the "
                        "unsupported model or tap)", formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    _part_options(pf)
    pf.add_argument("--pocket", type=int, default=1, help="pocket number 1..8")
    pf.add_argument("--uv", metavar="U,V", help="the tapped floor point [mm] (default: the floor centre, point 5)")
    src = pf.add_mutually_exclusive_group(required=True)
    src.add_argument("--frf-supported", metavar="FILE", help="supported tap: CSV freq_Hz,real_mm_per_N,imag_mm_per_N "
                     "(or the part's [pocket] frf_supported when FILE is 'part')")
    src.add_argument("--synthetic-pad", type=positive_float("--synthetic-pad"), metavar="K_A",
                     help="make a SYNTHETIC supported tap from the model with this k_a [N/mm^3] and fit it back")
    pf.add_argument("--freq", default="200:3000:80", metavar="LO:HI:N", help="frequencies of --synthetic-pad [Hz]")
    pf.add_argument("--modes", type=int, default=12, help="modes of the part for the unsupported receptance")
    pf.set_defaults(func=run_pad_fit)
    co = sub.add_parser("control", help="the floor-finishing pass under FCM at the pad's force (controllers' "
                        "collocated plant on the pocket floor's stiffness), next to the stationary pad",
                        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    _part_options(co)
    co.add_argument("--pocket", type=int, default=1, help="pocket number 1..8")
    co.add_argument("--v", type=float, help="the pass's line across the floor [mm] (default: the centre line)")
    _coefficient_options(co)
    co.set_defaults(func=run_control)
    ct = sub.add_parser("cycle-time", help="cycle time and MRR per closed pocket from the feeds, next to D.1 Table 2")
    _part_options(ct, solver=False)
    ct.set_defaults(func=run_cycle_time)


def _part_options(parser, *, solver: bool = True) -> None:
    parser.add_argument("--part", metavar="NAME|FILE", default=_DEFAULT_PART,
                        help="a pocketed part (shipped name or part file with a [pocket] section)")
    if solver:
        parser.add_argument("--pad-stiffness", type=positive_float("--pad-stiffness"),
                            help="pad stiffness per unit area k_a (default: the part's) [N/mm^3]")
        parser.add_argument("--pad-size", type=positive_float("--pad-size"),
                            help="side of the square pad (default: the part's) [mm]")
        parser.add_argument("--support-force", type=float, help="force pressing the pad (default: the part's) [N]")
        parser.add_argument("--element-mm", type=positive_float("--element-mm"),
                            help="in-plane element edge of the solid (default: the part's) [mm]")
    add_common_options(parser, force=False)


def _coefficient_options(parser) -> None:
    parser.add_argument("--coefficients", metavar="FILE",
                        help="coefficients.json of `thinwall fit --out` (default: the published Al 7075-T6 set)")
    parser.add_argument("--group", help="group of --coefficients")


def _coefficients(args):
    from pocket_milling.process import published_coefficients
    if getattr(args, "coefficients", None):
        from thinwall.parts.load import read_fit_coefficients
        name, coefficients = read_fit_coefficients(args.coefficients, args.group)
        return coefficients, f"{args.coefficients} (group {name})"
    return published_coefficients()


def _setup(args, *, solver: bool = True):
    """The part, its profile, pad and (optionally) solver from its [pocket] section and [[clamp]]s."""
    from pocket_milling.model import PocketSolver
    from pocket_milling.part_file import pocket_setup
    from thinwall.parts import resolve_part

    part = resolve_part(args.part)
    profile, pad, model = pocket_setup(part, pad_size_mm=getattr(args, "pad_size", None),
                                       pad_stiffness_N_per_mm3=getattr(args, "pad_stiffness", None),
                                       support_force_N=getattr(args, "support_force", None),
                                       element_mm=getattr(args, "element_mm", None))
    return part, profile, pad, (PocketSolver(model) if solver else None)


def _pairs(text: str, option: str) -> list[tuple[float, float]]:
    out = []
    for chunk in text.split(";"):
        parts = [c for c in chunk.split(",") if c.strip()]
        try:
            a, b = (float(c) for c in parts)
        except ValueError:
            raise InvalidParameterError(f"{option}: expected 'A,B;A,B' numbers [mm], got {text!r}") from None
        out.append((a, b))
    return out


def _patches(args, solver, pocket, *, single: bool):
    """The load patches asked for by ``--uv`` (floor) or ``--wall`` + ``--sh`` (side wall), with their
    coordinates. ``single``: exactly one point, the floor centre (probe point 5) by default;
    otherwise the 9 probe points by default. [mm]"""
    wall, sh = getattr(args, "wall", None), getattr(args, "sh", None)
    if wall is not None or sh is not None:
        if wall is None or sh is None:
            raise InvalidParameterError("--wall and --sh go together (side-wall points)")
        points = _pairs(sh, "--sh")
        coords = [{"wall": wall, "s_mm": s, "h_mm": h} for s, h in points]
        patches = [solver.wall_patch(args.pocket, wall, s, h) for s, h in points]
    else:
        default = [(pocket.length_mm / 2, pocket.width_mm / 2)] if single else pocket.probe_points_uv()
        points = default if args.uv is None else _pairs(args.uv, "--uv")
        coords = [{"u_mm": float(u), "v_mm": float(v)} for u, v in points]
        patches = [solver.floor_patch(args.pocket, u, v) for u, v in points]
    if single and len(patches) != 1:
        option = "--sh" if wall is not None else "--uv"
        raise InvalidParameterError(f"{option}: one point expected here, got {len(patches)}")
    return patches, coords


def _where(c: dict) -> str:
    """A point of :func:`_patches` in words."""
    if "wall" in c:
        return f"wall {c['wall']} s={c['s_mm']:g} h={c['h_mm']:g} mm"
    return f"floor u={c['u_mm']:g} v={c['v_mm']:g} mm"


def run_show(args) -> None:
    part, profile, pad, _ = _setup(args, solver=False)
    records = []
    for q in profile.pockets():
        records.append({"pocket": q.number, "x0_mm": q.x_mm[0], "x1_mm": q.x_mm[1], "y0_mm": q.y_mm[0],
                        "y1_mm": q.y_mm[1], "floor_mm": q.floor_mm, "depth_mm": q.top_mm - q.floor_mm,
                        "open_side": q.open_side or "-"})
    uv = profile.pockets()[0].probe_points_uv()
    text = (f"{part.label}: L-profile {profile.length_mm:g} x {profile.width_mm:g} x {profile.height_mm:g} mm, "
            f"{len(records)} pockets\n" + format_table(records) +
            "\nprobe points (u, v) [mm], every pocket: " + "; ".join(f"{u:g},{v:g}" for u, v in uv) +
            f"\npad: {pad.size_mm:g} x {pad.size_mm:g} mm, k_a = {pad.stiffness_N_per_mm3:g} N/mm^3, "
            f"pressed with {pad.force_N:g} N under the floor being cut")
    emit(args, records, text, probe_points_uv_mm=uv.tolist())


def run_stiffness(args) -> None:
    _, profile, pad, solver = _setup(args)
    pocket = profile.pocket(args.pocket)
    patches, coords = _patches(args, solver, pocket, single=False)
    k0 = solver.stiffness(patches)
    k1 = solver.stiffness(patches, pad_pocket=args.pocket, pad=pad)
    records = [{"pocket": args.pocket, **c, "stiffness_N_per_mm": float(a), "stiffness_pad_N_per_mm": float(b),
                "pad_gain_pct": float(100 * (b / a - 1)), "model": "pocket-solid (hex27 grid)"}
               for c, a, b in zip(coords, k0, k1)]
    text = (f"pocket {args.pocket}: static stiffness, {solver.model.patch_mm:g} mm patch, solid of "
            f"{solver.dofs} DOFs; pad {pad.size_mm:g} mm, k_a = {pad.stiffness_N_per_mm3:g} N/mm^3 under this "
            f"pocket's floor\n" + format_table(records))
    emit(args, records, text)


def _pocket_list(text: str, n: int) -> list[int]:
    out = []
    for chunk in text.split(","):
        if "-" in chunk:
            a, b = (int(c) for c in chunk.split("-"))
            out += list(range(a, b + 1))
        else:
            out.append(int(chunk))
    if not out or any(not 1 <= p <= n for p in out):
        raise InvalidParameterError(f"--pockets: pocket numbers 1..{n}, got {text!r}")
    return out


def run_form_error(args) -> None:
    from pocket_milling.process import pocket_tool
    from pocket_milling.study import carried_comparison, d1_comparison, pocket_study

    _, profile, pad, solver = _setup(args)
    coefficients, source = _coefficients(args)
    pockets = _pocket_list(args.pockets, len(profile.pockets()))
    study = pocket_study(solver, pocket_tool(), coefficients, pad, pockets=pockets)
    records = []
    for f in study["floors"]:
        for (u, v), e0, eh, ec, k0, ks in zip(f.uv_mm, f.unsupported_mm, f.pad_held_mm, f.pad_force_controlled_mm,
                                              f.stiffness_unsupported_N_per_mm, f.stiffness_pad_N_per_mm):
            records.append({"pocket": f.pocket, "where": "floor", "u_or_s_mm": float(u), "v_or_h_mm": float(v),
                            "CU_AU_mm": float(e0), "AS_force_controlled_mm": float(ec), "AS_pad_held_mm": float(eh),
                            "stiffness_N_per_mm": float(k0), "stiffness_pad_N_per_mm": float(ks)})
    for w in study["walls"]:
        for (wall, s, h), e0, es, k0, ks in zip(w.points, w.unsupported_mm, w.pad_mm, w.stiffness_unsupported_N_per_mm,
                                                w.stiffness_pad_N_per_mm):
            records.append({"pocket": w.pocket, "where": f"wall {wall}", "u_or_s_mm": float(s), "v_or_h_mm": float(h),
                            "CU_AU_mm": float(e0), "AS_force_controlled_mm": float(e0), "AS_pad_held_mm": float(es),
                            "stiffness_N_per_mm": float(k0), "stiffness_pad_N_per_mm": float(ks)})
    comparison = d1_comparison(study)
    lines = [f"static form error (SLE > 0 = undercut) [mm]; coefficients: {source}",
             f"floor-finishing force Fz = {study['floors'][0].floor_force_N:.1f} N (mean, on the tool); "
             f"pad {pad.size_mm:g} mm, k_a = {pad.stiffness_N_per_mm3:g} N/mm^3, {pad.force_N:g} N"]
    worst = {}
    for r in records:
        key = (r["pocket"], r["where"].split()[0])
        worst[key] = max(worst.get(key, 0.0), abs(r["CU_AU_mm"]))
    per_pocket = []
    for p in pockets:
        fl = [r for r in records if r["pocket"] == p and r["where"] == "floor"]
        wl = [r for r in records if r["pocket"] == p and r["where"] != "floor"]
        per_pocket.append({"pocket": p, "floor_CU_max_mm": max(abs(r["CU_AU_mm"]) for r in fl),
                           "floor_AS_fc_max_mm": max(abs(r["AS_force_controlled_mm"]) for r in fl),
                           "floor_AS_held_max_mm": max(abs(r["AS_pad_held_mm"]) for r in fl),
                           "wall_AU_max_mm": max(abs(r["CU_AU_mm"]) for r in wl),
                           "wall_AS_max_mm": max(abs(r["AS_pad_held_mm"]) for r in wl)})
    lines.append(format_table(per_pocket))
    lines.append("against D.1 (thesis 5.2.2):")
    lines.append(format_table([{k: r[k] for k in ("quantity", "unit", "model", "d1")} for r in comparison]))
    lines.append("AU = CU in the finishing-only models: both parts finish at 0.075 mm/tooth (Table 5.1).")
    carried = carried_comparison(study)
    lines.append("with roughing's error carried into finishing (the stock finishing really meets; roughing on the "
                 "finished part's compliance, an upper bound):")
    lines.append(format_table([{k: r[k] for k in ("quantity", "unit", "model", "d1")} for r in carried]))
    emit(args, records, "\n".join(lines), warnings=[], d1_comparison=comparison, per_pocket=per_pocket,
         d1_comparison_roughing_carried=carried,
         inputs={"coefficients_source": source, "pad_size_mm": pad.size_mm,
                 "pad_stiffness_N_per_mm3": pad.stiffness_N_per_mm3, "support_force_N": pad.force_N,
                 "element_mm": solver.model.element_mm, "dofs": solver.dofs})


def run_forces(args) -> None:
    from pocket_milling.process import CONDITIONS, cut_forces, load_process, pocket_cuts, pocket_tool

    coefficients, source = _coefficients(args)
    tool = pocket_tool()
    records = []
    for condition in CONDITIONS:
        for name, cut in pocket_cuts(load_process(condition)).items():
            f = cut_forces(tool, cut, coefficients)
            records.append({"condition": condition, "cut": name, "feed_mm_per_tooth": cut.feed_mm_per_tooth,
                            "axial_mm": cut.axial_depth_mm, "radial_mm": cut.radial_depth_mm,
                            "Fx_mean_N": f["mean_N"][0], "Fy_mean_N": f["mean_N"][1], "Fz_mean_N": f["mean_N"][2],
                            "Fy_max_abs_N": f["max_abs_N"][1], "Fz_max_abs_N": f["max_abs_N"][2]})
    text = (f"Table 5.1 cuts, tool 3 flutes D16 r4 helix 30 deg, down milling, 4000 rpm; force on the tool, tool "
            f"frame (Z = tool axis: the floor-normal force)\ncoefficients: {source}\n" + format_table(records))
    emit(args, records, text, inputs={"coefficients_source": source})


def run_cycle_time(args) -> None:
    from pocket_milling.cycle_time import identify_overheads, material_removal_rate_mm3_per_min, nominal_cycle_time
    from pocket_milling.process import CONDITIONS, load_process, pocket_tool
    import calibration_data

    _, profile, _, _ = _setup(args, solver=False)
    d, _ = calibration_data.load_parameters("pocket_conditions")
    d1 = d["cycle_time"]
    records = []
    for condition in CONDITIONS:
        ct = nominal_cycle_time(profile, load_process(condition), pocket_tool())
        t_d1 = d1[f"{condition}_machining_time_min"]
        records.append({"condition": condition, "roughing_min": ct.roughing_min,
                        "floor_finishing_min": ct.floor_finishing_min, "wall_finishing_min": ct.wall_finishing_min,
                        "total_min": ct.total_min, "mrr_mm3_per_min": ct.material_removal_rate_mm3_per_min,
                        "d1_total_min": t_d1,
                        "d1_mrr_mm3_per_min": d1[f"{condition}_material_removal_rate_mm3_per_min"],
                        "volume_over_d1_time_mm3_per_min": material_removal_rate_mm3_per_min(ct.pocket_volume_mm3,
                                                                                             t_d1)})
    split = identify_overheads(d1["aggressive_machining_time_min"], d1["conservative_machining_time_min"])
    saved_model = 100 * (1 - records[0]["total_min"] / records[1]["total_min"])
    saved_d1 = 100 * (1 - records[0]["d1_total_min"] / records[1]["d1_total_min"])
    text = (f"one closed pocket, {profile.pocket_length_mm:g} x {profile.pocket_width_mm:g} x "
            f"{profile.pocket_depth_mm:g} mm = {profile.pocket_volume_mm3():.0f} mm^3; nominal path, no air moves\n"
            + format_table(records) +
            f"\ntime saved aggressive vs conservative: model {saved_model:.1f} %, D.1 {saved_d1:.1f} % (the 37 %)"
            f"\nfrom D.1's two times (only the roughing feed differs): roughing {split['roughing_aggressive_min']:.2f} / "
            f"{split['roughing_conservative_min']:.2f} min, finishing + air {split['finishing_and_air_min']:.2f} min; "
            f"the nominal roughing takes {records[0]['roughing_min']:.2f} min: the real path removed "
            f"{100 * records[0]['roughing_min'] / split['roughing_aggressive_min']:.0f} % of the nominal rate")
    emit(args, records, text, d1_split=split)


def run_lobes(args) -> None:
    import numpy as np

    from pocket_milling.dynamics import part_modes, point_dynamics
    from stability.lobes import stability_lobes
    from stability.process import CuttingProcess
    from thinwall.cli._common import parse_float_list

    part, profile, pad, solver = _setup(args)
    coefficients, source = _coefficients(args)
    rpm = np.array(parse_float_list(args.rpm, option="--rpm"))
    process = CuttingProcess(flutes=3, ktc_N_per_mm2=coefficients.ktc, krc_N_per_mm2=coefficients.krc,
                             radial_immersion=2.0 / 16.0, milling="down", helix_deg=30.0)
    density, zeta = part.material.density_t_per_mm3, part.material.damping_ratio
    f0, v0 = part_modes(solver, density, args.modes)
    f1, v1 = part_modes(solver, density, args.modes, pad_pocket=args.pocket, pad=pad)
    records, warnings = [], []
    for s, h in _pairs(args.sh, "--sh"):
        patch = solver.wall_patch(args.pocket, args.wall, s, h)
        for label, f, v, pp in (("without pad", f0, v0, None), ("with pad", f1, v1, args.pocket)):
            dyn = point_dynamics(solver, patch, f, v, damping_ratio=zeta, pad_pocket=pp, pad=pad)
            lobes = stability_lobes(process, dyn, rpm, method="zoa")
            warnings += [w for w in lobes.warnings if w not in warnings]
            for n, limit in zip(rpm, lobes.depth_limit_mm):
                records.append({"pocket": args.pocket, "wall": args.wall, "s_mm": s, "h_mm": h, "support": label,
                                "rpm": float(n), "depth_limit_mm": float(limit),
                                "roughing_29_5_mm_stable": bool(limit >= 29.5)})
    text = (f"roughing a = 29.5 mm, b = 2 mm, 3 flutes, down milling, on pocket {args.pocket} wall {args.wall}; "
            f"{args.modes} modes of the part (lowest {f0[0]:.0f} Hz, {f1[0]:.0f} Hz with the pad); coefficients: "
            f"{source}\n" + format_table(records) +
            "\nthe feed (0.30 vs 0.15 mm/tooth) does not enter linear stability: it doubles the chip-thickness "
            "force and the static error, not the limiting depth")
    emit(args, records, text, warnings=warnings, frequencies_Hz=f0.tolist(), frequencies_pad_Hz=f1.tolist())


def run_frf(args) -> None:
    import numpy as np

    from pocket_milling.dynamics import part_modes, point_dynamics

    part, profile, pad, solver = _setup(args)
    q = profile.pocket(args.pocket)
    (patch,), (point,) = _patches(args, solver, q, single=True)
    where = _where(point)
    freq = _freq(args.freq)
    density, zeta = part.material.density_t_per_mm3, part.material.damping_ratio
    records, summary = [], []
    for label, pp in (("without pad", None), ("with pad", args.pocket)):
        fn, vectors = part_modes(solver, density, args.modes, pad_pocket=pp, pad=pad)
        dyn = point_dynamics(solver, patch, fn, vectors, damping_ratio=zeta, pad_pocket=pp, pad=pad)
        H = np.asarray(dyn.receptance_mm_per_N(freq)).reshape(-1)
        k_static = float(solver.stiffness([patch], pad_pocket=pp, pad=pad)[0])
        i = int(np.argmax(np.abs(H)))
        summary.append({"support": label, "lowest_mode_Hz": float(fn[0]), "peak_Hz": float(freq[i]),
                        "peak_receptance_mm_per_N": float(np.abs(H[i])), "static_stiffness_N_per_mm": k_static,
                        "modal_static_stiffness_N_per_mm": float(1 / np.real(dyn.receptance_mm_per_N([0.0])[0]))})
        records += [{"support": label, "freq_Hz": float(f), "receptance_mm_per_N": float(abs(z)),
                     "phase_deg": float(np.degrees(np.angle(z))), "real_mm_per_N": float(z.real),
                     "imag_mm_per_N": float(z.imag)} for f, z in zip(freq, H)]
    text = (f"pocket {args.pocket}, {where}: receptance from {args.modes} modes of the part (damping ratio "
            f"{zeta:g}; the pad adds its damping c_a = {pad.damping_N_s_per_mm3:g} N s/mm^3); pad {pad.size_mm:g} mm, "
            f"k_a = {pad.stiffness_N_per_mm3:g} N/mm^3\n" + format_table(summary) +
            "\n(modal static stiffness > static: the truncated modes' flexibility is left out)")
    emit(args, records, text, summary=summary)


def run_benchmark(args) -> None:
    from pathlib import Path

    from pocket_milling.benchmark import predict_measured, read_measured_sle, score_models
    from pocket_milling.part_file import pocket_section
    from pocket_milling.process import pocket_tool

    part, profile, pad, solver = _setup(args)
    if args.sle:
        path = Path(args.sle)
    else:
        entry = (pocket_section(part) or {}).get("measured_sle")
        if entry is None:
            raise InvalidParameterError(f"{part.label}: no [pocket] measured_sle; give --sle FILE "
                                        "(part,pocket,where,u_or_s_mm,v_or_h_mm,sle_mm)")
        path = part.file.parent / entry
    measured = read_measured_sle(path, len(profile.pockets()))
    coefficients, source = _coefficients(args)
    predicted = predict_measured(solver, pocket_tool(), coefficients, pad, measured)
    scores = score_models(predicted)
    synthetic = "SYNTHETIC" in path.read_text(encoding="utf-8").split("\n", 1)[0].upper()
    records = scores.to_dict("records")
    overall = scores[scores["part"] == "all"]
    best = {w: overall[overall["where"] == w].sort_values("rms_mm").iloc[0]["model"]
            for w in overall["where"].unique()}
    text = (f"{len(measured)} measured points of {path.name}" + (" (SYNTHETIC)" if synthetic else "")
            + f", pockets {sorted(measured['pocket'].unique().tolist())}; coefficients: {source}\n"
            + format_table([{k: r[k] for k in ("model", "part", "where", "points", "rms_mm", "max_abs_mm",
                                               "mean_mm")} for r in records])
            + "\nbest by rms over all parts: " + "; ".join(f"{w}: {m}" for w, m in best.items()))
    warnings = ["the measured errors are SYNTHETIC: the scores show the method, not the models' truth"] if synthetic else []
    emit(args, records, text, warnings=warnings, best_model=best, synthetic=synthetic,
         inputs={"sle": str(path), "coefficients_source": source, "element_mm": solver.model.element_mm})


def _freq(text: str):
    import numpy as np

    try:
        lo, hi, n = text.split(":")
        freq = np.linspace(float(lo), float(hi), int(n))
    except ValueError:
        raise InvalidParameterError(f"--freq: expected LO:HI:N [Hz], got {text!r}") from None
    if not (freq.size >= 2 and 0 <= freq[0] < freq[-1]):
        raise InvalidParameterError(f"--freq: need 0 <= LO < HI and N >= 2, got {text!r}")
    return freq


def _read_tap(path, force_N: float):
    import numpy as np
    import pandas as pd

    from stiffness.contact_fit import SupportedTap
    from thinwall_base.errors import InputFileError

    try:
        frame = pd.read_csv(path, comment="#", skipinitialspace=True)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise InputFileError(f"{path}: cannot read the supported tap test ({exc})") from None
    need = ("freq_Hz", "real_mm_per_N", "imag_mm_per_N")
    missing = [c for c in need if c not in frame.columns]
    if missing:
        raise InputFileError(f"{path}: missing column(s) {', '.join(missing)} (need {', '.join(need)})")
    values = frame[list(need)].apply(pd.to_numeric, errors="coerce").to_numpy()
    if not np.all(np.isfinite(values)):
        raise InputFileError(f"{path}: a missing or non-numeric value in {', '.join(need)}")
    return SupportedTap(force_N=force_N, freq_Hz=values[:, 0], receptance_mm_per_N=values[:, 1] + 1j * values[:, 2],
                        source=str(path))


def run_pad_fit(args) -> None:
    from dataclasses import replace
    from pathlib import Path

    import numpy as np

    from pocket_milling.dynamics import part_modes, point_dynamics
    from pocket_milling.pad_fit import fit_pad, synthetic_supported_tap
    from pocket_milling.part_file import pocket_section

    part, profile, pad, solver = _setup(args)
    q = profile.pocket(args.pocket)
    (patch,), (point,) = _patches(args, solver, q, single=True)
    u, v = point["u_mm"], point["v_mm"]
    density, zeta = part.material.density_t_per_mm3, part.material.damping_ratio
    if args.synthetic_pad is not None:
        truth = replace(pad, stiffness_N_per_mm3=args.synthetic_pad,
                        damping_N_s_per_mm3=pad.damping_N_s_per_mm3 * args.synthetic_pad / pad.stiffness_N_per_mm3)
        H, tap = synthetic_supported_tap(solver, patch, args.pocket, truth, _freq(args.freq),
                                         density_t_per_mm3=density, damping_ratio=zeta, n_modes=args.modes)
        label = f"SYNTHETIC supported tap from the model with k_a = {truth.stiffness_N_per_mm3:g} N/mm^3, " \
                f"c_a = {truth.damping_N_s_per_mm3:.3g} N s/mm^3"
    else:
        path = args.frf_supported
        if path == "part":
            entry = (pocket_section(part) or {}).get("frf_supported")
            if entry is None:
                raise InvalidParameterError(f"{part.label}: no [pocket] frf_supported; give --frf-supported FILE")
            path = part.file.parent / entry
        tap = _read_tap(Path(path), pad.force_N)
        f0, v0 = part_modes(solver, density, args.modes)
        bare = point_dynamics(solver, patch, f0, v0, damping_ratio=zeta)
        H = lambda f: np.asarray(bare.receptance_mm_per_N(f)).reshape(-1)  # noqa: E731
        label = f"supported tap {path}" + (" (SYNTHETIC)" if "SYNTHETIC" in Path(path).read_text()[:200].upper() else "")
    fit = fit_pad(solver, patch, args.pocket, pad, H, [tap])
    lo, hi = fit.stiffness_interval_N_per_mm3
    records = [{"pocket": args.pocket, "u_mm": u, "v_mm": v, "pad_mm": pad.size_mm, "support_force_N": pad.force_N,
                "point_stiffness_N_per_mm": fit.point_stiffness_N_per_mm,
                "point_damping_Ns_per_mm": fit.contact.damping_Ns_per_mm,
                "k_a_N_per_mm3": fit.pad.stiffness_N_per_mm3, "k_a_low_N_per_mm3": lo, "k_a_high_N_per_mm3": hi,
                "c_a_Ns_per_mm3": fit.pad.damping_N_s_per_mm3, "rms_relative_misfit": fit.contact.rms_relative_misfit,
                "part_k_a_N_per_mm3": pad.stiffness_N_per_mm3}]
    text = (f"pocket {args.pocket}, floor u={u:g} v={v:g} mm: {label}\n" + format_table(records) +
            "\n(the interval is the fit's noise only; mapping a point contact fitted on truncated modes onto the "
            "distributed bed biases k_a by about +10 to +20 % in the model's own round trips)")
    warnings = [] if fit.contact.rms_relative_misfit < 0.2 else [
        f"the point contact misfits the supported tap by {100 * fit.contact.rms_relative_misfit:.0f} % rms: tap over "
        "the pad, keep more --modes (the pad moves the floor's flexibility into higher modes), or the pad is not a "
        "linear spring bed; k_a is uncertain beyond its interval"]
    emit(args, records, text + "".join(f"\nwarning: {w}" for w in warnings), warnings=warnings)


def run_control(args) -> None:
    import numpy as np

    from pocket_milling.floor_control import floor_pass
    from pocket_milling.form_error import floor_errors
    from pocket_milling.process import pocket_tool

    part, profile, pad, solver = _setup(args)
    coefficients, source = _coefficients(args)
    tool = pocket_tool()
    fp = floor_pass(solver, args.pocket, tool, coefficients, v_mm=args.v, target_force_N=pad.force_N,
                    force_limit_N=part.support.force_limit_N if getattr(part, "support", None) else None)
    records = []
    for label, r in (("none (unsupported)", fp.unsupported), (f"fcm {pad.force_N:g} N, support following the tool",
                                                               fp.fcm)):
        records.append({"support": label, "sle_max_abs_mm": float(np.max(np.abs(r.sle_mm))),
                        "sle_mean_mm": float(np.mean(r.sle_mm)), "sle_min_mm": float(np.min(r.sle_mm)),
                        "sle_max_mm": float(np.max(r.sle_mm)),
                        "support_force_mean_N": float(np.mean(r.support_force_N)),
                        "support_force_max_N": float(np.max(r.support_force_N))})
    q = profile.pocket(args.pocket)
    uv = np.array([(f * q.length_mm, fp.v_mm) for f in (0.25, 0.5, 0.75)])
    f = floor_errors(solver, args.pocket, tool, coefficients, pad, uv_mm=uv)
    for label, e, fs in (("stationary pad, force-controlled", f.pad_force_controlled_mm, pad.force_N),
                         ("stationary pad, held", f.pad_held_mm, pad.force_N),
                         ("static, unsupported", f.unsupported_mm, 0.0)):
        records.append({"support": label + " (u = 1/4, 1/2, 3/4)", "sle_max_abs_mm": float(np.max(np.abs(e))),
                        "sle_mean_mm": float(np.mean(e)), "sle_min_mm": float(np.min(e)), "sle_max_mm": float(np.max(e)),
                        "support_force_mean_N": fs, "support_force_max_N": fs})
    text = (f"pocket {args.pocket} floor finishing along u at v = {fp.v_mm:g} mm (controllers' face-milling plant, "
            f"k from the solid; {len(fp.fcm.sle_mm)} samples); coefficients: {source}\n" + format_table(records) +
            "\nthe controllers' support is collocated with the tool (the thesis's head); D.1's pad is stationary "
            "under the floor centre: its rows are the static models at three points of the same line")
    emit(args, records, text)
