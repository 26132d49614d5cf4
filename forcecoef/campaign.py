"""A whole coefficient-fitting campaign in one call: trial table -> averages -> fits.

:func:`fit_trial_table` reads the trial table (:mod:`forcecoef.trials`),
reads every recording (:mod:`forcecoef.io`), averages it over whole
revolutions of steady cutting in the tool frame (:mod:`forcecoef.averaging`)
and regresses the averages on feed per group (:mod:`forcecoef.fit`). It is
the one pipeline behind ``thinwall fit`` and the report's coefficient
section; they only format and draw its :class:`TrialTableFit`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable, Iterator

from forcecoef.averaging import TrialAverage, average_trial
from forcecoef.axes import DynoAxes, handedness_warning, parse_dyno_axes
from forcecoef.fit import (AXES, COEFFICIENT_KEY_UNITS, COEFFICIENT_NAMES, COEFFICIENT_UNITS,
                           CoefficientFit, fit)
from forcecoef.io import parse_channels, read_recording
from forcecoef.trials import Trial, read_trial_table, unused_columns
from thinwall_base.errors import FitError

__all__ = ["TrialTableFit", "fit_trial_table"]


@dataclass(frozen=True, slots=True, kw_only=True)
class TrialTableFit:
    """The coefficients of every group of a trial table, with everything behind them.

    Parameters
    ----------
    table : Path
        The trial table, as given.
    trials : tuple of Trial
        Its rows, in table order.
    averages : tuple of TrialAverage
        Whole-revolution mean force on the tool of each trial (table order),
        with its window and baseline.
    fits : tuple of CoefficientFit
        One per group (sorted by spindle speed, then name): coefficients,
        95 % intervals, R^2, residuals, windows and the group's warnings.
    table_warnings : tuple of str
        Warnings about the table as a whole (e.g. a reflected axis mapping).
    """

    table: Path
    trials: tuple[Trial, ...]
    averages: tuple[TrialAverage, ...]
    fits: tuple[CoefficientFit, ...]
    table_warnings: tuple[str, ...] = ()

    def __iter__(self) -> Iterator[CoefficientFit]:
        return iter(self.fits)

    def __len__(self) -> int:
        return len(self.fits)

    @property
    def warnings(self) -> tuple[str, ...]:
        """The table's warnings, then every group's, in group order (empty when none)."""
        return self.table_warnings + tuple(w for result in self.fits for w in result.warnings)

    def __repr__(self) -> str:
        groups = ", ".join(
            f"{r.group}: Ktc={r.coefficients.ktc:.4g} Krc={r.coefficients.krc:.4g} "
            f"Kac={r.coefficients.kac:.4g} N/mm^2" for r in self.fits)
        return (f"TrialTableFit({str(self.table)!r}, {len(self.trials)} trials, "
                f"{len(self.fits)} group(s) [{groups}], {len(self.warnings)} warning(s))")

    def to_frame(self):
        """One row per group and coefficient (pandas DataFrame).

        Columns: ``group``, ``rpm`` [rev/min], ``coefficient``, ``unit``
        (N/mm^2 or N/mm), ``value``, ``ci95_low``, ``ci95_high`` (in ``unit``).
        """
        import pandas as pd

        rows = []
        for result in self.fits:
            values = result.coefficients.as_dict()
            for name in COEFFICIENT_NAMES:
                low, high = result.diagnostics.ci95[name]
                rows.append({"group": result.group, "rpm": result.rpm, "coefficient": name,
                             "unit": COEFFICIENT_UNITS[name], "value": float(values[name]),
                             "ci95_low": low, "ci95_high": high})
        return pd.DataFrame(rows)

    def group_records(self) -> list[dict]:
        """One dict per group, units in the keys (``Ktc_N_per_mm2``, ``Ktc_ci95_N_per_mm2``).

        Also ``r2_Fx``.., ``slope_Fx_N_per_mm``.., ``intercept_Fx_N``..,
        ``curvature_p_Fx``.. and ``n_trials``.
        """
        records = []
        for result in self.fits:
            d = result.diagnostics
            values = result.coefficients.as_dict()
            record = {"group": result.group, "rpm": d.rpm}
            for name in COEFFICIENT_NAMES:
                unit = COEFFICIENT_KEY_UNITS[name]
                record[f"{name}_{unit}"] = float(values[name])
                record[f"{name}_ci95_{unit}"] = list(d.ci95[name])
            for k, axis in enumerate(AXES):
                record[f"r2_{axis}"] = float(d.r2[k])
            for k, axis in enumerate(AXES):
                record[f"slope_{axis}_N_per_mm"] = float(d.slope_N_per_mm[k])
            for k, axis in enumerate(AXES):
                record[f"intercept_{axis}_N"] = float(d.intercept_N[k])
            for k, axis in enumerate(AXES):
                record[f"curvature_p_{axis}"] = float(d.curvature_p[k])
            record["n_trials"] = len(d.files)
            records.append(record)
        return records

    def trial_records(self) -> list[dict]:
        """One dict per trial, in group order then feed: its mean force, residual and window.

        Keys: ``group``, ``rpm``, ``file`` (the recording: the table's folder
        joined with its ``file`` cell),
        ``feed_mm_per_tooth``, ``mean_Fx_N``.., ``residual_Fx_N``..,
        ``window_start_s``, ``window_end_s``, ``revolutions``, ``window``
        (auto/given), ``baseline`` and ``dyno_axes``.
        """
        records = []
        for result in self.fits:
            d = result.diagnostics
            for k, average in enumerate(d.trials):
                record = {"group": result.group, "rpm": d.rpm, "file": d.files[k],
                          "feed_mm_per_tooth": float(d.feeds_mm_per_tooth[k])}
                for i, axis in enumerate(AXES):
                    record[f"mean_{axis}_N"] = float(d.mean_forces_N[k, i])
                for i, axis in enumerate(AXES):
                    record[f"residual_{axis}_N"] = float(d.residuals_N[k, i])
                record.update({"window_start_s": d.windows_s[k][0],
                               "window_end_s": d.windows_s[k][1],
                               "revolutions": d.revolutions[k], "window": average.window.method,
                               "baseline": average.baseline.kind,
                               "dyno_axes": average.dyno_axes})
                records.append(record)
        return records

    def feed_models(self) -> list[dict]:
        """Linear vs Kienzle (AIC) and quadratic (F-test) per group and axis (:mod:`forcecoef.curved`).

        One dict per group and axis: ``group``, ``axis``, ``aic_linear``,
        ``aic_kienzle``, ``kienzle_m``, ``kienzle_a``, ``quadratic_F``,
        ``quadratic_p``, ``preferred``. Reports only: the coefficients stay linear.
        """
        from forcecoef.curved import compare_feed_models

        records = []
        for result in self.fits:
            for c in compare_feed_models(result.diagnostics):
                records.append({"group": result.group, "axis": c.axis, "n_trials": c.n,
                                "aic_linear": c.aic_linear, "aic_kienzle": c.aic_kienzle,
                                "kienzle_m": c.kienzle_m, "kienzle_a": c.kienzle_a,
                                "quadratic_F": c.quadratic_F, "quadratic_p": c.quadratic_p,
                                "preferred": c.preferred})
        return records

    def trials_frame(self):
        """:meth:`trial_records` as a pandas DataFrame."""
        import pandas as pd

        return pd.DataFrame(self.trial_records())


def fit_trial_table(path, *, dyno_axes: DynoAxes | str | None = None, channels=None,
                    rate_Hz: float | None = None, allow_reflected_axes: bool = False,
                    progress: Callable[[Iterable[Trial]], Iterable[Trial]] | None = None
                    ) -> TrialTableFit:
    """Fit the cutting-force coefficients of every group of a trial table.

    Parameters
    ----------
    path : str or Path
        Trial table (:func:`forcecoef.trials.read_trial_table`).
    dyno_axes : DynoAxes or str, optional
        Mapping for rows without a ``dyno_axes`` value (default ``-x,-y,-z``).
    channels : str or sequence of 3 str, optional
        Names of the force channels in the recordings (default Fx, Fy, Fz).
    rate_Hz : float, optional
        Sampling rate of recordings without a time axis. [Hz]
    allow_reflected_axes : bool
        Accept a reflected mapping (determinant +1, :mod:`forcecoef.axes`)
        without a warning: for channels inverted on purpose.
    progress : callable, optional
        Wraps the iterable of trials while they are read (e.g. ``tqdm``).

    Returns
    -------
    TrialTableFit

    Raises
    ------
    InputFileError
        A bad trial table or recording (the message names the file).
    FitError
        A group cannot be fitted; the message names the trial table.
    """
    table = Path(path)
    channels = parse_channels(channels)
    trials = read_trial_table(table, dyno_axes=dyno_axes)
    averages = []
    for trial in (progress(trials) if progress is not None else trials):
        recording, _ = read_recording(trial.file, channels=trial.channels or channels,
                                      rate_Hz=rate_Hz)
        averages.append(average_trial(trial, recording))
    try:
        fits = fit(averages)
    except FitError as exc:   # name the trial table: the group errors cannot
        raise FitError(f"{table}: {exc}") from None
    notes = () if allow_reflected_axes else _handedness(trials)
    extra = unused_columns(trials)
    if extra:
        notes += (f"{table}: columns {list(extra)} are not trial-table columns: kept, not used",)
    return TrialTableFit(table=table, trials=trials, averages=tuple(averages), fits=fits,
                         table_warnings=notes)


def _handedness(trials) -> tuple[str, ...]:
    """One warning per reflected mapping, naming the rows that use it."""
    rows: dict[str, list[str]] = {}
    for trial in trials:
        if handedness_warning(trial.dyno_axes) is not None:
            rows.setdefault(str(trial.dyno_axes), []).append(str(trial.line))
    return tuple(f"{handedness_warning(parse_dyno_axes(axes))} (trial-table line(s) "
                 f"{', '.join(lines)})" for axes, lines in rows.items())
