#!/usr/bin/python3
"""The flap wave flume (cases/flap_flume.toml): the mean crest-to-trough height at WG2 within 8% of the target the
flap's stroke was set for by linear flap theory, the period within 2%, no particle lost, and the run's checks. With
--quick: the same case at l0 = 0.02 m (the tolerances unchanged), for CI."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402

args = v.arguments(__doc__, quick=True)
v.check_flume(args, "cases/flap_flume.toml", "flap_flume", "flap",
              lambda t: f"target H = {t['height']:.4f} m, T = {t['period']} s, flap angle amplitude "
                        f"{t['angle_amplitude'] * 57.29577951308232:.2f} deg", height_tolerance=0.08)
