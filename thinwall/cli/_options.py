"""Option groups that several subcommands share (``thinwall lobes``, ``thinwall simulate``): one text each."""

from __future__ import annotations

from thinwall.cli._common import nonnegative_float, positive_float, positive_int

__all__ = ["add_mode_option", "add_support_contact_options", "add_dask_options", "add_tool_tip_options"]


def add_mode_option(group, *, extra: str = "") -> None:
    """``--mode FN_HZ,ZETA,K_N_PER_MM`` (repeatable): a mode of the wall at the cutting point."""
    group.add_argument("--mode", action="append", metavar="FN_HZ,ZETA,K_N_PER_MM",
                       help="a mode of the wall normal to it at the cutting point (repeatable" + extra + ")")


def add_support_contact_options(group, *, stiffness_default: str, damping_default: str = "") -> None:
    """``--support-stiffness``/``--support-damping``: the support head's contact law."""
    group.add_argument("--support-stiffness", type=nonnegative_float("--support-stiffness"),
                       help=f"contact stiffness of the support head (default {stiffness_default}) [N/mm]")
    group.add_argument("--support-damping", type=nonnegative_float("--support-damping"),
                       help="contact damping of the support head"
                       + (f" (default {damping_default})" if damping_default else "") + " [N*s/mm]")


def add_tool_tip_options(group) -> None:
    """``--tool-mode`` (repeatable) and ``--tool-frf FILE``: the tool tip's FRF (stability.tool)."""
    group.add_argument("--tool-mode", action="append", metavar="FN_HZ,ZETA,K_N_PER_MM",
                       help="a mode of the tool tip normal to the wall (repeatable); its receptance adds to the "
                       "wall's (the relative tool-wall FRF)")
    group.add_argument("--tool-frf", metavar="FILE",
                       help="a tap test of the tool tip (UFF58 .uff/.unv or the FRF CSV of `thinwall frf`), fitted "
                       "with stiffness.fit_modal (with --part, default: its measurements.tool_frf)")


def add_dask_options(parser, *, what: str):
    """The group ``--workers``/``--scheduler``/``--scheduler-timeout`` (``thinwall.cli.lobes.dask_client``).

    ``what`` names the tasks ("the sdm chunks", "the passes"); returns the group for further options.
    """
    group = parser.add_argument_group("sweeps on Dask (pip install thinwall[sweep])")
    group.add_argument("--workers", type=positive_int("--workers"),
                       help=f"run {what} on a local Dask cluster of this many worker processes")
    group.add_argument("--scheduler", metavar="ADDRESS", help="run them on an existing Dask cluster (tcp://host:port)")
    group.add_argument("--scheduler-timeout", type=positive_float("--scheduler-timeout"), default=10.0,
                       help="how long to wait for --scheduler to answer [s]")
    return group
