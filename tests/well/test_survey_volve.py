"""Minimum curvature on a real survey of more than 3 km, shipped: the MWD trajectory of Volve well
NO 15/9-F-4 (3510 m MD, 3138 m TVD, 1070 m departure; Equinor's Volve data village, Equinor Open Data Licence,
tests/data/volve/LICENCE.md). Its positions from md/inc/azi alone agree with the file's own TVD,
north and east to 1 mm over the whole well."""

from pathlib import Path

import numpy as np
import pytest

import stickslip as ss

F4 = Path(__file__).resolve().parents[2] / "tests" / "data" / "volve" / "volve_F-4_trajectory.xml"


def test_volve_f4_positions_agree_with_the_files_own_to_a_millimetre():
    ds = ss.read_survey(F4)
    assert ds.sizes["md"] == 87 and float(ds.md[-1]) == 3510.0 and float(ds.md[0]) == 0.0
    assert ds.attrs["source"] == "volve_F-4_trajectory.xml (NO 15/9-F-4)"
    depart = np.hypot(ds.file_north.values, ds.file_east.values)
    assert float(ds.tvd[-1]) == pytest.approx(3138.06, abs=0.01) and depart.max() > 1000.0
    # the file's dispNs/dispEw are local displacements from the wellhead to true north
    # (aziRef "true north", gridCorUsed 0, magDeclUsed 0): no grid scale factor to undo
    for k in ("tvd", "north", "east"):
        err = np.abs(ds[k].values - ds[f"file_{k}"].values)
        assert err.max() < 1e-3, (k, err.max())
    # stations in rad (incl, azi) and m: a deviated well, inclination to 55°, departure 1070 m
    assert 55 < np.degrees(ds.inc.values.max()) < 55.5 and np.ptp(np.degrees(ds.azi.values)) > 200
