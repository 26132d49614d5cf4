"""Writer of DynoWare 2.5-style ASCII exports (the shipped example recordings, round-trip tests)."""

from __future__ import annotations

import numpy as np

from forcecoef.io._common import Recording

__all__ = ["format_dynoware"]


def format_dynoware(recording: Recording, *, header: dict | None = None, time_decimals: int = 5,
                    force_decimals: int = 3) -> str:
    """Text of a DynoWare 2.5-style ASCII export of ``recording`` (comma, decimal point).

    ``header`` overrides the 17 ``key:`` fields (keys without the colon);
    fields not given get neutral values, the sampling rate and measuring time
    come from the recording. Used for the shipped example recordings and the
    reader's round-trip tests.
    """
    fields = {"Path": "", "Filename": "", "Config ID": "", "Setup ID": "0", "Manipulated": "0",
              "Filename 1": " ", "Filename 2": " ", "Date": " ", "Time": " ",
              "Sampling rate [Hz]": f"{recording.sample_rate_Hz:.10g}",
              "Measuring time [s]": f"{recording.duration_s + recording.sample_interval_s:.10g}",
              "Delay time [s]": "0", "Cycle time [s]": "0", "Cycles": "1",
              "Samples per channel": str(recording.n_samples), "Cycle interval": "0",
              "Cycle No": "1"}
    fields.update(header or {})
    lines = ["DynoWare,Version 2.5.1.2"] + [f"{k}:,{v}" for k, v in fields.items()]
    lines.append(",".join(("Time",) + recording.channels))
    lines.append("s,N,N,N")
    data = np.column_stack([recording.time_s, recording.forces_N])
    fmt = ",".join([f"%.{time_decimals}f"] + [f"%.{force_decimals}f"] * 3)
    body = "\n".join(fmt % tuple(row) for row in data)
    return "\n".join(lines) + "\n" + body + "\n"
