"""CPU time of the report's stability section alone (compute, no PNG), in this checkout or another.

    .venv/bin/python benchmarks/report_stability_section.py            # this checkout
    PYTHONPATH=/work/main .venv/bin/python benchmarks/report_stability_section.py   # e.g. main, before

Single-threaded BLAS, process CPU time (the machine is shared, so wall time says little); prints
the section's answer so the numbers behind the time are visible.
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def main() -> int:
    import reports.sections.stability as section
    from reports.context import ReportContext

    context = ReportContext()
    context.stiffness_map(section.FE_MODEL)  # the shared FE map is built once per report, not by the section
    t0 = time.process_time()
    result = section.build(context)
    cpu = time.process_time() - t0
    print(f"{section.__file__}\nstability section: {cpu:.1f} s CPU")
    print(result.answer)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
