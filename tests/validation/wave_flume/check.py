#!/usr/bin/python3
"""The piston wave flume (cases/wave_flume.toml) against linear piston theory: the mean crest-to-trough height at
WG2 (2 m from the piston) over the waves between the wave train's arrival and the return of the beach's reflection
within 5% of the theory, their period within 2% of the piston's, H(WG6) / H(WG2) at least 0.85 (aim 0.95), no
particle lost, and the run's checks (speed, walls). Waves are counted by zero up-crossings (validation.py,
`waves`). With --quick: the same case at l0 = 0.02 m (the tolerances unchanged), for CI."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import validation as v  # noqa: E402

args = v.arguments(__doc__, quick=True)
v.check_flume(args, "cases/wave_flume.toml", "wave_flume", "piston",
              lambda t: f"piston theory H = {t['height']:.4f} m, T = {t['period']} s, L = {t['wavelength']:.3f} m, "
                        f"c_g = {t['group_velocity']:.3f} m/s", height_tolerance=0.05, min_ratio=0.85)
