"""Regenerate this folder's Volve files from a clone of github.com/f0nzie/volve-drilling (a copy of
Equinor's Volve data village folder "WITSML Realtime drilling data"; see LICENCE.md):

    python tests/data/volve/make_volve_excerpt.py /path/to/volve-drilling

The trajectory is copied whole. The log is an excerpt of rows: everything up to the first
``<data>`` element as in the file (header, ``logCurveInfo``, ``mnemonicList``, ``unitList``), then
rows ROWS of its ``<data>`` elements, then the file's closing tags; nothing else is changed.
"""

import re
import sys
from pathlib import Path

WELL = "witsml/Norway-Statoil-NO 15_$47$_9-F-9/1/log/1/9/1/00003.xml"
TRAJECTORY = "witsml/Norway-Statoil-NO 15_$47$_9-F-4/1/trajectory/1.xml"
ROWS = slice(3300, 3900)
HERE = Path(__file__).resolve().parent


def excerpt(text: str, rows: slice) -> str:
    spans = [m.span() for m in re.finditer(r"<data>[^<]*</data>", text)]
    head, tail = text[:spans[0][0]], text[spans[-1][1]:]
    return head + "".join(text[a:b] for a, b in spans[rows]) + tail


def main(clone):
    clone = Path(clone)
    log = (clone / WELL).read_text(encoding="utf-8")
    (HERE / "volve_F-9A_GenTime_rows3300-3899.xml").write_text(excerpt(log, ROWS), encoding="utf-8")
    (HERE / "volve_F-4_trajectory.xml").write_bytes((clone / TRAJECTORY).read_bytes())


if __name__ == "__main__":
    main(sys.argv[1])
