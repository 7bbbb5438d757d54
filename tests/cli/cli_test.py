#!/usr/bin/python3
"""The command line as a user meets it: check, run, overrides, refusals that leave nothing behind, failures that
lose nothing, progress output, and runs that do not depend on the thread count."""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools", "python"))
import mps_results  # noqa: E402

MPS = os.environ.get("MPS", os.path.join(ROOT, "build", "mps"))
DAM = os.path.join(ROOT, "cases", "dam_break.toml")


def mps(*args):
    return subprocess.run([MPS, *args], capture_output=True, text=True)


class CommandLine(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mps_cli_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assert_refused(self, case, key, words):
        """`mps check` and `mps run` both refuse the case with exit code 2, naming the key with the words, and
        the run creates no folder."""
        for command in ("check", "run"):
            out = os.path.join(self.tmp, "never")
            r = mps(command, case, *(["--out", out] if command == "run" else []))
            self.assertEqual(r.returncode, 2, (key, r.stdout, r.stderr))
            self.assertIn(f"{key}: ", r.stderr, key)
            self.assertIn(words, r.stderr, key)
            self.assertFalse(os.path.exists(out))

    def test_check_prints_counts_reference_values_and_courant(self):
        r = mps("check", DAM)
        self.assertEqual(r.returncode, 0, r.stderr)
        for words in ("3200 fluid", "402 wall", "816 dummy", "n0 = 6.5397", "lambda = 3.7071", "courant", "delta_t",
                      "P-PND-DF-HG", "NPCD", "collisions  below 0.8 l0", "speed bound 7.18 m/s"):
            self.assertIn(words, r.stdout)
        self.assertNotIn("warning", r.stdout)
        # turning the collisions off is said before anything runs
        r = mps("check", DAM, "--set", "collision.enabled=false")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("warning     collisions are off", r.stdout)
        # a time step at which the fastest particles would cross l0 in one step is flagged before anything runs
        r = mps("check", DAM, "--set", "time.dt=2e-3")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("flow Courant number is above 1", r.stdout)

    def test_every_shipped_and_benchmark_case_passes_check(self):
        # a case file that no longer reads (a key moved into the wrong table) must not wait for a long run to show
        for folder in ("cases", os.path.join("benchmarks", "cases")):
            for name in sorted(os.listdir(os.path.join(ROOT, folder))):
                if name.endswith(".toml"):
                    r = mps("check", os.path.join(ROOT, folder, name))
                    self.assertEqual(r.returncode, 0, f"{folder}/{name}: {r.stderr}")

    def test_command_line_mistakes_get_one_line_and_the_usage(self):
        # CLI11's own exit codes (105, 106, 109) and its "not in range 1 to 1.79769e+308" are not for users
        for args, words in ((("run", DAM, "--threads", "0"), "--threads: Value 0 not in range 1 to 1024"),
                            (("run", DAM, "--thread", "1"), "--thread is not an option of mps run (did you mean --threads?)"),
                            (("chek", DAM), '"chek" is not a command of mps; did you mean "check"?'),
                            (("run", DAM, "extra"), 'unexpected argument "extra"'),
                            (("run",), "CASE is required"),
                            (("study", DAM, "--dt", "1e-3"), "--schemes is required"),
                            ((), "give a command: run, resume, check or study")):
            r = mps(*args)
            self.assertEqual(r.returncode, 2, (args, r.stderr))
            lines = r.stderr.splitlines()
            self.assertTrue(lines[0].startswith("error: " + words), (args, lines[0]))
            self.assertTrue(lines[1].startswith("usage: mps"), r.stderr)
            self.assertLessEqual(len(lines), 3, r.stderr)
            self.assertNotIn("1.79769", r.stderr)
        self.assertEqual(mps("run", "--help").returncode, 0)

    def test_resume_says_what_a_folder_is_when_it_is_not_a_stopped_run(self):
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty)
        r = mps("resume", empty)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn(f"cannot resume {empty}: it is not a run folder: no checkpoint.mps", r.stderr)
        self.assertEqual(os.listdir(empty), [], "nothing is written into it (not even the lock)")
        r = mps("resume", os.path.join(self.tmp, "missing"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("no such run folder", r.stderr)

    def test_bad_input_names_the_key_and_creates_nothing(self):
        out = os.path.join(self.tmp, "never")
        r = mps("run", DAM, "--out", out, "--set", "particles.spacing=-0.01", "--set", "time.dtt=1")
        self.assertEqual(r.returncode, 2)
        self.assertIn("particles.spacing: must be greater than 0", r.stderr)
        self.assertIn("time.dtt: unknown key (did you mean 'time.dt'?)", r.stderr)
        self.assertFalse(os.path.exists(out))

    def test_run_writes_a_complete_run_folder(self):
        out = os.path.join(self.tmp, "run")
        r = mps("run", DAM, "--out", out, "--quiet", "--set", "time.end=0.003", "--set", "time.output_interval=0.0015")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout, "")
        s = mps_results.read_summary(out)
        self.assertEqual(s["status"], "completed")
        self.assertEqual(s["steps"], 10)
        self.assertEqual(s["particles"], {"fluid": 3200, "wall": 402, "dummy": 816, "rigid": 0, "total": 4418})
        for key in ("wall_seconds", "seconds_per_step", "microseconds_per_particle_step", "git_commit", "time_per_stage"):
            self.assertIn(key, s)
        self.assertGreater(s["ppe"]["mean_iterations"], 0)
        self.assertEqual(s["settings"]["time"]["end"], 0.003)  # the override is in the resolved settings
        snaps = mps_results.snapshots(out)
        self.assertEqual([round(t, 6) for t, _ in snaps], [0.0, 0.0015, 0.003])
        last = mps_results.read_vtu(snaps[-1][1])
        for field in ("pressure", "velocity", "kind", "free_surface", "number_density", "points"):
            self.assertIn(field, last)
        self.assertEqual(last["velocity"].shape, (4418, 3))
        self.assertEqual(sorted(set(last["kind"].tolist())), [0, 1, 2])
        d = mps_results.read_sensors(out)
        self.assertEqual(list(d)[:1], ["t"])
        self.assertEqual(len(d["t"]), 11)
        solver = mps_results.read_sensors(out, "solver.csv")
        self.assertEqual(solver["step"].tolist(), list(range(1, 11)))
        self.assertTrue((solver["ppe_residual"] <= 1e-8).all())
        self.assertEqual(solver["ppe_iterations"].mean(), s["ppe"]["mean_iterations"])
        with open(os.path.join(out, "case.toml")) as f:
            self.assertIn("end = 0.003", f.read())
        # the quick look of the sensors, next to sensors.csv; output.plot = false leaves it out
        self.assertGreater(os.path.getsize(os.path.join(out, "sensors.png")), 10000)
        with open(os.path.join(out, "sensors.csv")) as f:
            self.assertEqual(f.readline().strip(), "t [s],front [m],column_height [m],p_right_wall [Pa],max_speed [m/s]")
        bare = os.path.join(self.tmp, "bare")
        r = mps("run", DAM, "--out", bare, "--quiet", "--set", "time.end=0.003", "--set", "output.plot=false")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertFalse(os.path.exists(os.path.join(bare, "sensors.png")))

    def test_a_failing_run_says_why_and_keeps_its_outputs(self):
        out = os.path.join(self.tmp, "fail")
        r = mps("run", DAM, "--out", out, "--quiet", "--set", "pressure.max_iterations=2")
        self.assertEqual(r.returncode, 1)
        self.assertIn("step 1 (t = 0.0003 s): the pressure solve did not converge", r.stderr)
        s = mps_results.read_summary(out)
        self.assertEqual(s["status"], "failed")
        self.assertIn("did not converge", s["reason"])
        snaps = mps_results.snapshots(out)
        self.assertEqual(len(snaps), 2)  # t = 0 and the failing state
        mps_results.read_vtu(snaps[-1][1])
        self.assertEqual(len(mps_results.read_sensors(out)["t"]), 1)

    def test_particles_leaving_the_domain_are_counted(self):
        case = os.path.join(self.tmp, "falling.toml")
        with open(case, "w") as f:
            f.write("[particles]\nspacing = 0.01\n[time]\ndt = 1e-3\nend = 0.3\n[domain]\nmargin = 0.2\nmax_lost_fraction = 1.0\n"
                    "[[geometry.fluid]]\nmin = [0.0, 0.0]\nmax = [0.1, 0.1]\n")
        out = os.path.join(self.tmp, "falling")
        r = mps("run", case, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("left the domain", r.stdout)
        s = mps_results.read_summary(out)
        self.assertEqual(s["particles_lost"], 100)
        # and a run that loses more than it may stops
        r = mps("run", case, "--out", out, "--quiet", "--overwrite", "--set", "domain.max_lost_fraction=0.5")
        self.assertEqual(r.returncode, 1)
        self.assertIn("left the domain, more than 50%", r.stderr)

    def falling_block(self, extra=""):
        case = os.path.join(self.tmp, "falling.toml")
        with open(case, "w") as f:
            f.write("[particles]\nspacing = 0.01\n[time]\ndt = 1e-3\nend = 0.3\n[domain]\nmargin = 5.0\n"
                    "max_lost_fraction = 1.0\n" + extra + "[[geometry.fluid]]\nmin = [0.0, 0.0]\nmax = [0.1, 0.1]\n")
        return case

    def test_a_particle_faster_than_the_speed_bound_is_told_once_and_where(self):
        # a block in free fall reaches 2.9 m/s at 0.3 s: above a bound of 0.5 m/s from t = 0.05 s on
        case = self.falling_block("speed_bound = 0.5\n")
        out = os.path.join(self.tmp, "bound")
        r = mps("run", case, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        warnings = [l for l in r.stderr.splitlines() if l.startswith("warning:")]
        self.assertEqual(len(warnings), 1, r.stderr)
        self.assertIn("faster than the speed bound 0.5 m/s (domain.speed_bound)", warnings[0])
        self.assertIn("from its nearest particle", warnings[0])
        checks = mps_results.read_summary(out)["checks"]
        first = checks["first_over_speed_bound"]
        self.assertLessEqual(first["step"], 51)  # g t > 0.5 m/s from t = 0.051 s
        self.assertGreater(first["speed"], 0.5)
        self.assertIn("nearest particle", first["where"])
        self.assertGreater(checks["fastest_fluid_particle"]["speed"], 2.8)
        # --quiet prints nothing, the summary still has it
        r = mps("run", case, "--out", out, "--quiet", "--overwrite")
        self.assertEqual((r.returncode, r.stdout, r.stderr), (0, "", ""))
        self.assertEqual(mps_results.read_summary(out)["checks"]["first_over_speed_bound"]["step"], first["step"])

    def test_a_speed_explosion_stops_the_run_and_says_where(self):
        case = self.falling_block("speed_bound = 0.5\nmax_speed = 1.0\n")
        out = os.path.join(self.tmp, "explosion")
        r = mps("run", case, "--out", out, "--quiet")
        self.assertEqual(r.returncode, 1)
        self.assertRegex(r.stderr, r"step \d+ \(t = [0-9.]+ s\): fluid particle \d+ moves at 1.0\d* m/s, faster than "
                                   r"domain.max_speed = 1 m/s: \(")
        self.assertIn("a step earlier it was at", r.stderr)
        s = mps_results.read_summary(out)
        self.assertEqual(s["status"], "failed")
        self.assertIn("faster than domain.max_speed", s["reason"])

    def test_a_particle_that_crosses_into_a_wall_is_reported(self):
        # a block pressed against a thin wall (no dummies, no collisions) by a sideways gravity of 40 g
        case = os.path.join(self.tmp, "press.toml")
        with open(case, "w") as f:
            f.write("[particles]\nspacing = 0.01\n[time]\ndt = 1e-3\nend = 0.02\n[fluid]\ngravity = [-400.0, 0.0]\n"
                    "[collision]\nenabled = false\n[domain]\nmin = [-0.5, -0.5]\nmax = [0.5, 0.5]\nmax_lost_fraction = 1.0\n"
                    "max_speed = 1e6\n[[geometry.wall]]\nname = \"left\"\ntype = \"polyline\"\n"
                    "points = [[0.0, 0.2], [0.0, 0.0], [0.3, 0.0]]\ndummy_layers = 0\n"
                    "[[geometry.fluid]]\nmin = [0.0, 0.0]\nmax = [0.05, 0.1]\n")
        out = os.path.join(self.tmp, "press")
        r = mps("run", case, "--out", out)
        self.assertIn("warning: step 5 (t = 0.005 s): fluid particle", r.stderr)
        self.assertIn("crossed the surface of wall 'left' (geometry.wall[0]) into the solid", r.stderr)
        self.assertIn("Collisions are off", r.stderr)
        checks = mps_results.read_summary(out)["checks"]
        self.assertGreater(checks["wall_entries"], 0)
        self.assertEqual(checks["first_wall_entry"]["step"], 5)
        self.assertIn("'left'", checks["first_wall_entry"]["where"])

    PISTON_TANK = ("[particles]\nspacing = 0.02\n[time]\ndt = 2e-3\nend = {end}\noutput_interval = 0.1\n"
                   "[[geometry.wall]]\nname = \"floor\"\ntype = \"polyline\"\npoints = [[{back}, 0.0], [1.0, 0.0], [1.0, 0.4]]\n"
                   "[[geometry.wall]]\nname = \"piston\"\ntype = \"polyline\"\npoints = [[0.0, 0.4], [0.0, 0.0]]\n"
                   "[geometry.wall.motion]\n{motion}\n"
                   "[[geometry.fluid]]\nmin = [0.0, 0.0]\nmax = [1.0, 0.2]\n"
                   "[[sensor]]\nname = \"g\"\ntype = \"water_level\"\nx = 0.5\n{sensors}")

    def piston_case(self, motion, end="0.2", back="-0.2", sensors=""):
        self.cases = getattr(self, "cases", 0) + 1
        case = os.path.join(self.tmp, f"piston{self.cases}.toml")
        with open(case, "w") as f:
            f.write(self.PISTON_TANK.format(end=end, back=back, motion=motion, sensors=sensors))
        return case

    def test_wave_makers_are_checked_before_anything_runs(self):
        sine = 'type = "translation"\nlaw = "sine"\namplitude = 0.02\nperiod = 1.0'
        with open(os.path.join(self.tmp, "bad.csv"), "w") as f:
            f.write("t,x\n0,0\n0.1,0.001\n0.1,0.002\n")
        with open(os.path.join(self.tmp, "text.csv"), "w") as f:
            f.write("# a comment\nt,x\n0,0\n0.1,zero\n")
        with open(os.path.join(self.tmp, "short.csv"), "w") as f:
            f.write("t,x\n0,0\n0.1,0.001\n")
        cases = [
            (self.piston_case('type = "translation"\nlaw = "series"\nfile = "nowhere.csv"'),
             "geometry.wall[1].motion.file", "nowhere.csv: cannot be read"),
            (self.piston_case('type = "translation"\nlaw = "series"\nfile = "bad.csv"'),
             "geometry.wall[1].motion.file", "bad.csv, line 4: t = 0.1 s does not increase"),
            (self.piston_case('type = "translation"\nlaw = "series"\nfile = "text.csv"'),
             "geometry.wall[1].motion.file", "text.csv, line 4: not 2 numbers"),
            (self.piston_case('type = "translation"\nlaw = "series"\nfile = "short.csv"'),
             "geometry.wall[1].motion.file", "ends at t = 0.1 s, before the end of the run"),
            (self.piston_case(sine.replace("period = 1.0", "period = -1.0")),
             "geometry.wall[1].motion.period", "must be greater than 0"),
            (self.piston_case('type = "translation"\nlaw = "wave"\nheight = -0.01\nperiod = 1.0'),
             "geometry.wall[1].motion.height", "must be greater than 0"),
            (self.piston_case('type = "translation"\nlaw = "wave"\nheight = 0.18\nperiod = 1.0'),
             "geometry.wall[1].motion.height", "such a wave breaks"),
            (self.piston_case('type = "rotation"\nhinge = [0.5, 0.0]\nlaw = "sine"\namplitude = 5.0\nperiod = 1.0'),
             "geometry.wall[1].motion.hinge", "from the wall's surface"),
            (self.piston_case(sine.replace("0.02", "0.15"), back="-0.1"),
             "geometry.wall[1].motion", "leaves the wall it rests on"),
            (self.piston_case(sine.replace("0.02", "0.15"), back="-0.4",
                              sensors='[[geometry.wall]]\nname = "back"\ntype = "polyline"\n'
                                      'points = [[-0.12, 0.4], [-0.12, 0.0]]\n'),
             "geometry.wall[1].motion", "meets wall 'back'"),
            (self.piston_case(sine, sensors='[[sensor]]\nname = "p"\ntype = "wall_pressure"\nwall = "wal"\nheight = 0.1\n'),
             "sensor[1].wall", 'no wall is named "wal"'),
        ]
        for case, key, words in cases:
            self.assert_refused(case, key, words)
        # a good one prints what linear theory expects of it
        r = mps("check", self.piston_case(sine))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("wave maker  'piston' (geometry.wall[1]) (piston, sine): T = 1 s", r.stdout)
        self.assertIn("stroke S = 0.04 m", r.stdout)

    def body_case(self, body, extra=""):
        """A 1 m tank 0.3 m deep with the given [[body]] text (and more), at l0 = 0.01 m."""
        path = os.path.join(self.tmp, f"body{len(os.listdir(self.tmp))}.toml")
        with open(path, "w") as f:
            f.write('[particles]\nspacing = 0.01\n[time]\ndt = 1e-3\nend = 0.01\n'
                    '[[geometry.wall]]\ntype = "box"\nmin = [0.0, 0.0]\nmax = [1.0, 0.5]\n'
                    '[[geometry.fluid]]\nmin = [0.0, 0.0]\nmax = [1.0, 0.3]\n'
                    f'[[body]]\n{body}\n{extra}')
        return path

    def test_bodies_are_checked_before_anything_runs(self):
        box = 'name = "box"\ntype = "rectangle"\nmin = [0.4, 0.27]\nmax = [0.5, 0.32]\nmass = 3.4'
        second = '[[body]]\nname = "b2"\ntype = "rectangle"\nmin = [0.45, 0.27]\nmax = [0.55, 0.32]\nmass = 3.4'
        cases = [
            (box.replace("[0.4, 0.27]", "[1.2, 0.27]").replace("[0.5, 0.32]", "[1.3, 0.32]"), "", "body[0]",
             "lies outside the walls"),
            (box.replace("[0.4, 0.27]", "[-0.01, 0.27]").replace("[0.5, 0.32]", "[0.09, 0.32]"), "", "body[0]",
             "closer than 0.75 l0 to wall"),
            (box, second, "body[1]", "overlaps or touches another body"),
            (box.replace("mass = 3.4", "mass = 0.0"), "", "body[0].mass", "must be greater than 0"),
            (box.replace("mass = 3.4", "mass = -1.0"), "", "body[0].mass", "must be greater than 0"),
            (box + "\ninertia = 0.0", "", "body[0].inertia", "must be greater than 0"),
            (box + "\ndensity = 500.0", "", "body[0].mass", "give either density"),
            ('name = "p"\ntype = "polygon"\npoints = [[0.4, 0.27], [0.5, 0.32], [0.5, 0.27], [0.4, 0.32]]\nmass = 1.0',
             "", "body[0].points", "the polygon crosses itself"),
            (box + '\nfixed = ["yaw"]', "", "body[0].fixed", '"yaw" is not one of'),
            (box, '[[sensor]]\nname = "h"\ntype = "body"\nbody = "bx"\nquantity = "heave"\n', "sensor[0].body",
             'no body is named "bx"'),
        ]
        for body, extra, key, words in cases:
            self.assert_refused(self.body_case(body, extra), key, words)
        # a good one: its mass, inertia and draft; a dense one is accepted and said to sink
        r = mps("check", self.body_case(box))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("body        'box' (body[0]): 50 particles, area 0.005 m^2, mass 3.4 kg/m (density 680 kg/m^3)",
                      r.stdout)
        self.assertIn("floats at an Archimedes draft of 0.034 m in still water (level 0.3 m)", r.stdout)
        r = mps("check", self.body_case(box.replace("mass = 3.4", "density = 2500.0")))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("denser than the fluid (1000 kg/m^3): it sinks", r.stdout)
        # and it runs, with its sensors in sensors.csv
        out = os.path.join(self.tmp, "run")
        r = mps("run", self.body_case(box, '[[sensor]]\nname = "h"\ntype = "body"\nbody = "box"\nquantity = "heave"\n'),
                "--out", out, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("h", mps_results.read_sensors(out))

    def test_a_series_motion_is_kept_in_the_run_folder_and_repeats(self):
        with open(os.path.join(self.tmp, "stroke.csv"), "w") as f:
            f.write("# piston displacement\nt,x_m\n")
            for k in range(31):
                f.write(f"{0.01 * k},{-0.01 * (0.01 * k) ** 0.5}\n")
        case = self.piston_case('type = "translation"\nlaw = "series"\nfile = "stroke.csv"', end="0.1",
                                sensors='[[sensor]]\nname = "fx"\ntype = "wall_force"\nwall = "piston"\ncomponent = "fx"\n')
        first = os.path.join(self.tmp, "first")
        r = mps("run", case, "--out", first, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.exists(os.path.join(first, "motion_wall1_stroke.csv")))
        with open(os.path.join(first, "case.toml")) as f:
            self.assertIn("motion_wall1_stroke.csv", f.read())
        again = os.path.join(self.tmp, "again")
        r = mps("run", os.path.join(first, "case.toml"), "--out", again, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        a, b = mps_results.read_sensors(first), mps_results.read_sensors(again)
        self.assertEqual(a["fx"].tolist(), b["fx"].tolist())
        self.assertGreater(abs(a["fx"][-1]), 0)  # the piston pushes water

    def test_progress_lines_when_not_a_terminal(self):
        r = mps("run", DAM, "--out", os.path.join(self.tmp, "p"), "--set", "time.end=0.006")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = [l for l in r.stdout.splitlines() if l.startswith("t = ")]
        self.assertGreaterEqual(len(lines), 2)
        self.assertIn("steps/s", lines[-1])
        self.assertIn("PPE", lines[-1])
        self.assertNotIn("\r", r.stdout)
        self.assertIn("time split", r.stdout)

    def test_the_live_progress_line_fits_the_terminal(self):
        # on a terminal of 60 columns every rewrite of the line is at most 59 wide: no trail of wrapped lines
        import fcntl
        import pty
        import struct
        import termios
        master, slave = pty.openpty()
        fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 60, 0, 0))
        run = subprocess.Popen([MPS, "run", DAM, "--out", os.path.join(self.tmp, "tty"), "--set", "time.end=0.3",
                                "--set", "output.snapshots=false"], stdout=slave, stderr=subprocess.DEVNULL)
        os.close(slave)
        text = b""
        while True:
            try:
                chunk = os.read(master, 65536)
            except OSError:  # the run has closed its end
                break
            if not chunk:
                break
            text += chunk
        self.assertEqual(run.wait(), 0)
        os.close(master)
        rewrites = [part for line in text.decode().split("\n") for part in line.split("\r") if part.startswith("t = ")]
        self.assertGreaterEqual(len(rewrites), 2, text)
        for part in rewrites:
            self.assertLessEqual(len(part.rstrip("\r\n")), 59, part)
        self.assertIn("\r", text.decode())

    def test_study_runs_every_combination_and_compares_them(self):
        out = os.path.join(self.tmp, "study")
        r = mps("study", DAM, "--schemes", "O-PND,P-PND-DF-HG", "--dt", "3e-4,1.5e-4", "--sensor", "front", "--out", out,
                "--quiet", "--set", "time.end=0.003", "--set", "output.snapshots=false")
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("O-PND_dt3e-4", "P-PND-DF-HG_dt3e-4", "O-PND_dt1.5e-4", "P-PND-DF-HG_dt1.5e-4"):
            s = mps_results.read_summary(os.path.join(out, name))
            self.assertEqual(s["status"], "completed", name)
            self.assertEqual(s["scheme"], name.split("_")[0])
        import csv
        with open(os.path.join(out, "study.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([(r["scheme"], r["dt"]) for r in rows],
                         [("O-PND", "3e-4"), ("P-PND-DF-HG", "3e-4"), ("O-PND", "1.5e-4"), ("P-PND-DF-HG", "1.5e-4")])
        for key in ("mean", "max", "oscillation_index", "ppe_mean_iterations", "wall_seconds"):
            self.assertIn(key, rows[0])
        self.assertTrue(os.path.exists(os.path.join(out, "study_dt3e-4.png")))
        self.assertEqual(mps_results.read_summary(os.path.join(out, "O-PND_dt1.5e-4"))["steps"], 20)
        self.assertEqual({r["sensor"] for r in rows}, {"front"})

        # a later study into the same folder keeps the earlier rows: a combination run again replaces its row
        # in place, a new one is appended; rows computed with another window are dropped, not mixed in
        def study_rows(*args):
            r = mps("study", DAM, "--sensor", "front", "--out", out, "--quiet", "--set", "time.end=0.003",
                    "--set", "output.snapshots=false", *args)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(out, "study.csv")) as f:
                return [(r["scheme"], r["dt"], r["window"]) for r in csv.DictReader(f)]
        # a combination whose folder holds a run is refused before anything runs, unless --overwrite
        r = mps("study", DAM, "--sensor", "front", "--out", out, "--quiet", "--set", "time.end=0.003",
                "--schemes", "P-PND,O-PND", "--dt", "3e-4")
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("1 of the study's 2 run folders hold runs already", r.stderr)
        self.assertIn("O-PND_dt3e-4: dam_break, completed (0.003 s, 10 steps)", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "P-PND_dt3e-4")), "nothing ran")
        self.assertEqual(study_rows("--overwrite", "--schemes", "P-PND,O-PND", "--dt", "3e-4"),
                         [("O-PND", "3e-4", "0.2"), ("P-PND-DF-HG", "3e-4", "0.2"), ("O-PND", "1.5e-4", "0.2"),
                          ("P-PND-DF-HG", "1.5e-4", "0.2"), ("P-PND", "3e-4", "0.2")])
        self.assertEqual(study_rows("--overwrite", "--schemes", "O-PND", "--dt", "3e-4", "--window", "0.001"),
                         [("O-PND", "3e-4", "0.001")])

    def test_study_refuses_bad_input_before_running(self):
        out = os.path.join(self.tmp, "never")
        for args, words in ((["--schemes", "X-PND", "--sensor", "front"], "is not one of"),
                            (["--schemes", "O-PND", "--sensor", "nope"], "no sensor named"),
                            (["--schemes", "O-PND", "--sensor", "front", "--set", "time.end=-1"], "time.end")):
            r = mps("study", DAM, "--dt", "2e-4", "--out", out, *args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn(words, r.stderr)
            self.assertFalse(os.path.exists(out))

    def test_every_class_of_bad_input_gets_its_message(self):
        """The table of docs/robustness.md: each class of bad input, its exit code and the words of its message."""
        def case(text):
            self.cases = getattr(self, "cases", 0) + 1
            path = os.path.join(self.tmp, f"bad{self.cases}.toml")
            with open(path, "w") as f:
                f.write(text)
            return path
        with open(DAM) as f:
            dam = f.read()
        refused = [
            (case(dam + "\n[time\n"), [], "bad1.toml: line", "line"),  # TOML syntax
            (case(dam.replace("[particles]", "[particles]\nspacingg = 0.01")), [], "particles.spacingg",
             "unknown key (did you mean 'particles.spacing'?)"),
            (DAM, ["--set", "time.dt=-1"], "time.dt", "must be greater than 0"),  # out of range
            (DAM, ["--set", "particles.spacing=1e-6"], "particles.spacing", "use a larger spacing"),  # 1e11 particles
            (DAM, ["--set", "geometry.fluid[0].max=[5.0, 0.3]"], "geometry.fluid[0]", ""),  # inconsistent geometry
        ]
        for path, sets, key, words in refused:
            for command in ("check", "run"):
                out = os.path.join(self.tmp, "never")
                r = mps(command, path, *sets, *(["--out", out] if command == "run" else []))
                self.assertEqual(r.returncode, 2, (key, r.stdout, r.stderr))
                self.assertIn(key, r.stderr)
                self.assertIn(words, r.stderr, key)
                self.assertFalse(os.path.exists(out))
        # wrong type
        r = mps("check", DAM, "--set", "time.end=\"long\"")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("time.end: ", r.stderr)
        # the case file: missing, or a folder
        for path, words in ((os.path.join(self.tmp, "nowhere.toml"), "cannot be opened"), (self.tmp, "is a folder")):
            r = mps("check", path)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn(words, r.stderr)
        # an output folder that cannot be made (under a file)
        blocker = os.path.join(self.tmp, "a_file")
        open(blocker, "w").close()
        r = mps("run", DAM, "--out", os.path.join(blocker, "run"), "--quiet", "--set", "time.end=0.001")
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("cannot prepare the run folder", r.stderr)

    def write_case(self, name, text):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    BOX_TANK = """[case]
name = "box_tank"
[particles]
spacing = 0.02
[time]
dt = 2e-3
end = 0.02
[[geometry.wall]]
name = "tank"
type = "box"
min = [0.0, 0.0]
max = [2.0, 0.5]
[[geometry.wall]]
name = "piston"
type = "polyline"
points = [[0.3, 0.5], [0.3, 0.0]]
solid_side = "right"
[geometry.wall.motion]
type = "translation"
law = "sine"
amplitude = 0.02
period = 1.0
[[geometry.fluid]]
min = [0.3, 0.0]
max = [2.0, 0.3]
[[sensor]]
name = "P1"
type = "wall_pressure"
wall = "tank"
height = 0.1
"""

    def test_sensors_say_where_they_are_and_never_silently_read_nothing(self):
        # a box-shaped tank has two faces at the probe's height: refused, with both faces and how to choose
        r = mps("check", self.write_case("box.toml", self.BOX_TANK))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("sensor[0]: wall 'tank' (geometry.wall[0]) has 2 faces at the height 0.1 m (at (0, 0.1) m "
                      "with normal into the fluid (1, 0); at (2, 0.1) m with normal into the fluid (-1, 0)): choose "
                      "one with normal = [nx, ny]", r.stderr)
        # the face behind the piston, chosen: accepted, and warned as dry, with its key
        r = mps("check", self.write_case("behind.toml", self.BOX_TANK + "normal = [1.0, 0.0]\n"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("P1 [Pa]          pressure on wall 'tank' (geometry.wall[0]) at (0, 0.1) m, on its face from "
                      "(0, 0.5) to (0, 0) m with normal into the fluid (1, 0)", r.stdout)
        self.assertIn("note        sensor[0]: 'P1' is dry at t = 0: no fluid in the region it reads", r.stdout)
        # the end wall: wet, no warning; every sensor's place is printed, and in summary.json
        case = self.write_case("end.toml", self.BOX_TANK + "normal = [-1.0, 0.2]\n[[sensor]]\nname = \"G\"\n"
                               "type = \"water_level\"\nx = 1.0\n[[sensor]]\nname = \"F\"\ntype = \"wall_force\"\n"
                               "wall = \"tank\"\ncomponent = \"fx\"\nnormal = [-1.0, 0.0]\n")
        r = mps("check", case)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("warning", r.stdout)
        self.assertNotIn("note", r.stdout)
        self.assertIn("at (2, 0.1) m, on its face from (2, 0) to (2, 0.5) m with normal into the fluid (-1, 0): the "
                      "mean of 2 first-layer wall particle(s) within 0.03 m; 2 fluid particles there at t = 0", r.stdout)
        self.assertIn("G [m]            free-surface elevation at x = 1 m", r.stdout)
        self.assertIn("F [N/m]          x force of the fluid's pressure on wall 'tank' (geometry.wall[0]), per unit span: "
                      "25 first-layer wall particles over 0.5 m of its surface (its faces with normal into the fluid "
                      "near (-1, 0))", r.stdout)
        out = os.path.join(self.tmp, "end")
        r = mps("run", case, "--out", out, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        sensors = mps_results.read_summary(out)["sensors"]
        self.assertEqual([(x["name"], x["unit"]) for x in sensors], [("P1", "Pa"), ("G", "m"), ("F", "N/m")])
        self.assertEqual(sensors[1]["fluid_particles_at_start"], 30)  # two columns of 15
        with open(os.path.join(out, "sensors.csv")) as f:
            self.assertEqual(f.readline().strip(), "t [s],P1 [Pa],G [m],F [N/m]")
        # a face that is not there
        r = mps("check", self.write_case("none.toml", self.BOX_TANK + "normal = [0.0, 1.0]\n"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("no face of wall 'tank' (geometry.wall[0]) at the height 0.1 m has its normal within 45 degrees "
                      "of normal = (0, 1)", r.stderr)

    def test_messages_point_at_the_real_mistake(self):
        tank = self.BOX_TANK + "normal = [-1.0, 0.0]\n"
        def problems(text):
            r = mps("check", self.write_case("mistake.toml", text))
            self.assertEqual(r.returncode, 2, r.stderr)
            return [l.strip() for l in r.stderr.splitlines()[1:]]
        # a sensor type typo: one message, with the valid types (not three, two of them false)
        self.assertEqual(problems(tank.replace('type = "wall_pressure"', 'type = "wallpressure"')),
                         ['sensor[0].type: "wallpressure" is not one of "pressure", "water_level", "front", '
                          '"fluid_speed", "wall_pressure", "wall_force", "body"'])
        # a motion switched from sine to wave: the sine's key is named as such
        self.assertEqual(problems(tank.replace('law = "sine"', 'law = "wave"\nheight = 0.02')),
                         ['geometry.wall[1].motion.amplitude: is not a key here: it belongs to law = "sine"'])
        # a polyline traced with the solid on the fluid's side
        floor = tank.replace('[[geometry.wall]]\nname = "tank"\ntype = "box"\nmin = [0.0, 0.0]\nmax = [2.0, 0.5]',
                             '[[geometry.wall]]\nname = "tank"\ntype = "polyline"\n'
                             'points = [[0.0, 0.5], [0.0, 0.0], [2.0, 0.0], [2.0, 0.5]]\nsolid_side = "left"')
        found = problems(floor)
        self.assertTrue(any(p.startswith("geometry.fluid[0]:") and "lies on the solid side of 'tank' "
                            "(geometry.wall[0]): its solid_side may be reversed" in p for p in found), found)
        # a body near a wall: the wall by its name
        found = problems(tank + '[[body]]\nname = "b"\ntype = "rectangle"\nmin = [1.9, 0.1]\nmax = [2.02, 0.2]\n'
                         'density = 500.0\n')
        self.assertTrue(any("body[0]: is closer than 0.75 l0 to wall 'tank' (geometry.wall[0])" in p for p in found),
                        found)

    def test_a_wave_maker_says_which_way_it_starts_and_can_start_the_other(self):
        # the sine and wave laws start away from the water (s = -A sin wt); start = "forward" starts into it, the
        # same motion half a period on
        wall = os.path.join(ROOT, "cases", "wave_impact_wall.toml")
        r = mps("check", wall)
        self.assertIn("it first moves away from the water", r.stdout)
        r = mps("check", wall, "--set", 'geometry.wall[2].motion.start="forward"')
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("it first moves into the water", r.stdout)
        r = mps("check", wall, "--set", 'geometry.wall[2].motion.start="inward"')
        self.assertEqual(r.returncode, 2)
        self.assertIn('geometry.wall[2].motion.start: "inward" is not one of "backward", "forward"', r.stderr)
        out = os.path.join(self.tmp, "forward")
        r = mps("run", wall, "--out", out, "--quiet", "--set", 'geometry.wall[2].motion.start="forward"',
                "--set", "time.end=0.1", "--set", "output.snapshots=false")
        self.assertEqual(r.returncode, 0, r.stderr)
        s = mps_results.read_summary(out)
        self.assertEqual(s["wave_makers"][0]["first_move"], "into the water")
        self.assertEqual(s["settings"]["geometry"]["wall"][2]["motion"]["start"], "forward")
        # pushed into the water, the piston feels more of the water's push than drawn back from it
        back = os.path.join(self.tmp, "backward")
        r = mps("run", wall, "--out", back, "--quiet", "--set", "time.end=0.1", "--set", "output.snapshots=false")
        self.assertEqual(r.returncode, 0, r.stderr)
        forward, backward = mps_results.read_sensors(out)["Fx_piston"], mps_results.read_sensors(back)["Fx_piston"]
        self.assertGreater(abs(forward[-1]), abs(backward[-1]) + 20)

    def test_check_warns_about_settings_outside_what_the_docs_found_to_work(self):
        # the default c_s = 2 m/s at l0 = 5 mm where still water matters (a wave maker): delta_t 2.5 ms
        case = self.write_case("fine.toml", self.BOX_TANK.replace("spacing = 0.02", "spacing = 0.005")
                               + "normal = [-1.0, 0.0]\n")
        r = mps("check", case)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("warning     pressure.c_s: c_s = 2 m/s at l0 = 0.005 m makes delta_t = l0 / c_s = 2.5 ms", r.stdout)
        self.assertIn("c_s = 1 m/s keeps the paper's delta_t of 5 ms", r.stdout)
        r = mps("check", case, "--set", "pressure.c_s=1.0")
        self.assertNotIn("warning", r.stdout)

    def test_two_runs_into_one_folder_are_refused(self):
        out = os.path.join(self.tmp, "run")
        first = subprocess.Popen([MPS, "run", DAM, "--out", out, "--quiet", "--set", "time.end=0.3",
                                  "--set", "output.snapshots=false"], stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL)
        for _ in range(200):  # until the first run has taken the folder
            if os.path.exists(os.path.join(out, "summary.json")):
                break
            time.sleep(0.05)
        second = mps("run", DAM, "--out", out, "--quiet", "--set", "time.end=0.001")
        self.assertEqual(second.returncode, 3, second.stderr)
        self.assertIn(f"another run (process {first.pid}) is writing into this folder", second.stderr)
        self.assertEqual(first.wait(), 0)
        self.assertEqual(mps_results.read_summary(out)["status"], "completed")
        # once the first has ended, the folder holds its completed run: refused without --overwrite, replaced with
        r = mps("run", DAM, "--out", out, "--quiet", "--set", "time.end=0.001")
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn(f"{out} holds a run already: dam_break, completed (0.3 s, 1000 steps)", r.stderr)
        self.assertEqual(mps("run", DAM, "--out", out, "--quiet", "--overwrite", "--set", "time.end=0.001").returncode, 0)
        self.assertEqual(mps_results.read_summary(out)["steps"], 3)

    def test_a_full_disk_stops_the_run_with_a_clear_message_and_a_valid_checkpoint(self):
        disk = os.path.join(self.tmp, "disk")
        os.makedirs(disk)
        if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=3m", "tmpfs", disk], capture_output=True).returncode:
            self.skipTest("a small file system cannot be mounted here (needs root)")
        settings = ("--set", "time.end=0.05", "--set", "time.output_interval=0.002")
        try:
            # snapshots of 390 kB every 0.002 s and checkpoints of 440 kB every 0.003 s fill 3 MB by t = 0.01 s
            out = os.path.join(disk, "run")
            r = mps("run", DAM, "--out", out, "--quiet", "--checkpoint-every", "0.003", *settings)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn("No space left on device", r.stderr)
            self.assertIn("cannot write", r.stderr)
            self.assertEqual(mps_results.read_summary(out)["status"], "failed")
            self.assertTrue(os.path.exists(os.path.join(out, "checkpoint.mps")), os.listdir(out))
            # moved to a disk with room, the run goes on from its last checkpoint to the end
            moved = os.path.join(self.tmp, "moved")
            shutil.copytree(out, moved)
        finally:
            subprocess.run(["umount", disk])
        r = mps("resume", moved, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        reference = os.path.join(self.tmp, "reference")
        self.assertEqual(mps("run", DAM, "--out", reference, "--quiet", *settings).returncode, 0)
        self.assert_same_outputs(reference, moved)

    # checkpoints and resume: a dam break of 200 steps, snapshots every 0.01 s, the reference run uninterrupted
    SHORT = ("--set", "time.end=0.06", "--set", "time.output_interval=0.01")

    def reference_run(self):
        out = os.path.join(self.tmp, "uninterrupted")
        r = mps("run", DAM, "--out", out, "--quiet", "--threads", "2", *self.SHORT)
        self.assertEqual(r.returncode, 0, r.stderr)
        return out

    def assert_same_outputs(self, a, b):
        """The sensors, the collection and every snapshot of b are those of a, to the bit."""
        def outputs(folder):
            return sorted(n for n in os.listdir(folder)
                          if n in ("sensors.csv", "particles.pvd") or (n.startswith("particles_") and n.endswith(".vtu")))
        self.assertEqual(outputs(a), outputs(b))
        for name in outputs(a):
            with open(os.path.join(a, name), "rb") as fa, open(os.path.join(b, name), "rb") as fb:
                self.assertTrue(fa.read() == fb.read(), f"{name} differs")
        # solver.csv too, but for its step_seconds (a clock)
        def solver_rows(folder):
            with open(os.path.join(folder, "solver.csv")) as f:
                return [line.rsplit(",", 1)[0] for line in f]
        self.assertEqual(solver_rows(a), solver_rows(b))

    def start_run(self, out, *extra):
        with open(os.path.join(self.tmp, os.path.basename(out) + ".log"), "w") as log:  # the child keeps its own
            return subprocess.Popen([MPS, "run", DAM, "--out", out, "--threads", "2", *self.SHORT, *extra],
                                    stdout=log, stderr=subprocess.STDOUT, text=True)

    def kill_and_resume(self, command, out):
        """Starts `command` (an `mps run` into `out`), kills it outright once it has written two checkpoints,
        resumes it on one thread and returns the resume's result (its exit status checked)."""
        run = subprocess.Popen(command)
        self.wait_for(run, lambda: os.path.exists(os.path.join(out, "checkpoint.previous.mps")), "two checkpoints")
        run.kill()
        run.wait()
        r = mps("resume", out, "--threads", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        return r

    def wait_for(self, process, condition, what, limit=600.0):
        # up to ten minutes (it returns as soon as the condition holds): the sanitized build is ten times slower,
        # and a run forced to 2 threads beside another busy process was seen 5 to 46 times slower; one minute
        # failed on 2026-12-21 with two other runs on the machine
        deadline = time.monotonic() + limit
        while time.monotonic() < deadline:
            if condition():
                return
            if process.poll() is not None:
                self.fail(f"the run ended (status {process.returncode}) before {what}")
            time.sleep(0.005)
        self.fail(f"no {what} after {limit:g} s")

    def test_a_killed_run_resumes_from_its_checkpoint_to_the_same_bits_on_another_thread_count(self):
        reference = self.reference_run()
        out = os.path.join(self.tmp, "killed")
        run = self.start_run(out, "--checkpoint-every", "0.02")
        # the summary is brought up to date at every checkpoint: a kill leaves one that says how far the run got
        def summary_at_second_checkpoint():
            try:
                return mps_results.read_summary(out)["checkpoints"] == 2
            except (OSError, ValueError, KeyError):
                return False
        self.wait_for(run, summary_at_second_checkpoint, "a summary at the second checkpoint")
        run.kill()  # SIGKILL: nothing of the run's own runs after this
        run.wait()
        s = mps_results.read_summary(out)
        self.assertEqual((s["status"], s["steps"], s["checkpoints"]), ("running", 133, 2))  # as the kill left it
        self.assertAlmostEqual(s["simulated_time"], 0.0399, places=9)
        self.assertIn("its last checkpoint is at step 133", s["reason"])
        # `run` instead of `resume` loses nothing: it is refused, and says what to type
        def stamps():  # of the run's files (the lock file records the last process to take the folder)
            return {n: os.path.getmtime(os.path.join(out, n)) for n in os.listdir(out) if n != ".mps.lock"}
        before = stamps()
        r = mps("run", DAM, "--out", out, *self.SHORT)
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("stopped without finishing (killed, or the machine went down) at t = 0.0399 s (step 133), "
                      "with a checkpoint", r.stderr)
        self.assertIn(f"mps resume {out}", r.stderr)
        self.assertIn("--overwrite", r.stderr)
        self.assertEqual(stamps(), before)
        r = mps("resume", out, "--threads", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("resuming    dam_break from step 133 ", r.stdout)
        self.assert_same_outputs(reference, out)
        s = mps_results.read_summary(out)
        self.assertEqual((s["status"], s["steps"]), ("completed", 200))
        self.assertGreater(s["resumed_at_step"], 0)
        # a completed run keeps no checkpoint
        self.assertEqual([n for n in os.listdir(out) if n.startswith("checkpoint")], [])
        r = mps("resume", out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("its run completed (0.06 s, 200 steps): there is nothing to go on with", r.stderr)

    def test_a_floating_body_in_the_waves_of_a_flap_resumes_to_the_same_bits(self):
        # the body's state, the flap's series motion and its copy in the run folder go on from the checkpoint
        case = os.path.join(ROOT, "cases", "floating_box.toml")
        coarse = ("--set", "particles.spacing=0.01", "--set", "time.end=0.12", "--set", "time.output_interval=0.04",
                  "--set", "time.output_times=[]")
        reference = os.path.join(self.tmp, "box")
        r = mps("run", case, "--out", reference, "--quiet", *coarse)
        self.assertEqual(r.returncode, 0, r.stderr)
        out = os.path.join(self.tmp, "box_killed")
        r = self.kill_and_resume([MPS, "run", case, "--out", out, "--quiet", "--checkpoint-every", "0.04", *coarse], out)
        self.assertIn("resuming    floating_box from step 80 ", r.stdout)
        self.assert_same_outputs(reference, out)

    def test_an_absorbing_piston_resumes_to_the_same_bits(self):
        # the active absorption's history, its filtered error and its running mean go on from the checkpoint
        motion = ('type = "translation"\nlaw = "sine"\namplitude = 0.02\nperiod = 0.8\nabsorption = true\n'
                  'absorption_start = 0.05')
        case = self.piston_case(motion, end="0.36", back="-0.3")
        reference = os.path.join(self.tmp, "absorbing")
        r = mps("run", case, "--out", reference, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(mps_results.read_summary(reference)["wave_makers"][0]["absorption"])
        out = os.path.join(self.tmp, "absorbing_killed")
        r = self.kill_and_resume([MPS, "run", case, "--out", out, "--quiet", "--checkpoint-every", "0.12"], out)
        self.assert_same_outputs(reference, out)

    def test_a_3d_run_resumes_to_the_same_bits_and_studies(self):
        # the 3D path end to end: a case file with dimension = 3 runs, a killed run resumes from its checkpoint to
        # the same sensors.csv, and mps study runs its schemes
        case = os.path.join(ROOT, "cases", "still_water_3d.toml")
        short = ["--set", "time.end=0.06", "--set", "output.plot=false", "--quiet"]
        reference = os.path.join(self.tmp, "still_3d")
        r = mps("run", case, "--out", reference, *short)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(mps_results.read_summary(reference)["checks"]["fastest_fluid_particle"]["position"]), 3)
        out = os.path.join(self.tmp, "still_3d_killed")
        r = self.kill_and_resume([MPS, "run", case, "--out", out, "--checkpoint-every", "0.02", *short], out)
        self.assert_same_outputs(reference, out)
        r = mps("study", case, "--schemes", "O-PND", "--dt", "1e-3", "--sensor", "p_bottom", "--out",
                os.path.join(self.tmp, "study_3d"), "--set", "time.end=0.01", "--set", "output.snapshots=false",
                "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.exists(os.path.join(self.tmp, "study_3d", "study.csv")))

    def test_absorption_is_for_a_piston_moved_by_a_sine_or_a_wave(self):
        with open(os.path.join(self.tmp, "stroke.csv"), "w") as f:
            f.write("t,x\n0,0\n1,0.01\n")
        case = self.piston_case('type = "translation"\nlaw = "series"\nfile = "stroke.csv"\nabsorption = true')
        r = mps("check", case)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("geometry.wall[1].motion.absorption: active absorption is for a piston", r.stderr)

    def test_ctrl_c_and_sigterm_stop_after_a_checkpoint_and_the_run_resumes(self):
        reference = self.reference_run()
        for sig in (signal.SIGINT, signal.SIGTERM):
            out = os.path.join(self.tmp, sig.name)
            run = self.start_run(out)  # no periodic checkpoints: the signal's is the only one
            sensors = os.path.join(out, "sensors.csv")
            self.wait_for(run, lambda: os.path.exists(sensors) and os.path.getsize(sensors) > 600, "samples")
            run.send_signal(sig)
            self.assertEqual(run.wait(), 130, sig.name)
            with open(os.path.join(self.tmp, sig.name + ".log")) as f:
                log = f.read()
            self.assertIn("stopping after this step, with a checkpoint", log)
            self.assertIn(f"to go on from there: mps resume {out}", log)
            s = mps_results.read_summary(out)
            self.assertEqual(s["status"], "interrupted", sig.name)
            self.assertEqual(s["checkpoints"], 1)
            self.assertLess(s["steps"], 200)
            self.assertTrue(os.path.exists(os.path.join(out, "checkpoint.mps")))
            r = mps("resume", out, "--quiet")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assert_same_outputs(reference, out)

    def test_a_second_signal_stops_at_once(self):
        # a run whose steps take long enough that the second signal lands inside one
        case = os.path.join(ROOT, "cases", "wave_impact_wall.toml")
        out = os.path.join(self.tmp, "twice")
        run = subprocess.Popen([MPS, "run", case, "--out", out, "--set", "particles.spacing=0.004"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        summary = os.path.join(out, "summary.json")
        self.wait_for(run, lambda: os.path.exists(summary), "the run's start")
        time.sleep(0.5)
        run.send_signal(signal.SIGINT)
        # the second signal once the first has been taken (two SIGINTs pending at once are one: on a busy
        # machine, sent 2 ms apart, the second was lost once), within the step it asked to end
        first = ""
        while "stopping after this step" not in first:
            line = run.stderr.readline()
            self.assertNotEqual(line, "", "the run ended without taking the first signal")
            first += line
        run.send_signal(signal.SIGINT)
        _, err = run.communicate(timeout=30)
        err = first + err
        self.assertEqual(run.returncode, 130, err)
        self.assertIn("stopped at once (a second signal)", err)
        self.assertEqual(mps_results.read_summary(out)["status"], "running")  # nothing more was written

    def test_a_checkpoint_that_is_not_this_runs_is_refused_and_a_torn_one_passed_over(self):
        out = os.path.join(self.tmp, "stopped")
        run = self.start_run(out, "--checkpoint-every", "0.02")
        self.wait_for(run, lambda: os.path.exists(os.path.join(out, "checkpoint.previous.mps")), "two checkpoints")
        run.kill()
        run.wait()
        def files(folder):
            result = {}
            for n in sorted(os.listdir(folder)):
                if n == ".mps.lock":  # the process number of the last one to take the folder
                    continue
                with open(os.path.join(folder, n), "rb") as f:
                    result[n] = f.read()
            return result
        # another case: its case.toml changed in the folder
        case = os.path.join(out, "case.toml")
        with open(case) as f:
            text = f.read()
        with open(case, "w") as f:
            f.write(re.sub(r"kinematic_viscosity = .*", "kinematic_viscosity = 2e-06", text))
        before = files(out)
        r = mps("resume", out)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("its case.toml (or a series file it reads) is not the one the checkpoint was written for",
                      r.stderr)
        self.assertEqual(files(out), before, "a refused resume changes nothing")
        with open(case, "w") as f:
            f.write(text)
        # another build: the same program with one byte more
        other = os.path.join(self.tmp, "mps_other")
        shutil.copy(MPS, other)
        with open(other, "ab") as f:
            f.write(b"\0")
        r = subprocess.run([other, "resume", out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("its checkpoint was written by another build of mps", r.stderr)
        # a torn newest checkpoint: the one before serves
        newest = os.path.join(out, "checkpoint.mps")
        with open(newest, "r+b") as f:
            f.truncate(os.path.getsize(newest) // 2)
        r = mps("resume", out, "--threads", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("passed over checkpoint.mps: damaged or cut short", r.stdout)
        self.assertIn("from step 67 ", r.stdout)
        self.assert_same_outputs(self.reference_run(), out)

    def test_results_do_not_depend_on_the_thread_count(self):
        # nor on the threads' shares of the loops: measured (the default) or equal (--static-split)
        outs = []
        for threads, split in (("1", []), ("2", []), ("2", ["--static-split"])):
            out = os.path.join(self.tmp, "threads" + threads + "".join(split))
            r = mps("run", DAM, "--out", out, "--quiet", "--threads", threads, "--set", "time.end=0.015",
                    "--set", "output.snapshots=false", *split)
            self.assertEqual(r.returncode, 0, r.stderr)
            outs.append(mps_results.read_sensors(out))
            with open(os.path.join(out, "summary.json")) as f:
                shares = json.load(f)["thread_shares"]
            if threads == "2" and not split and shares:  # the time-weighted shares of the two threads
                self.assertEqual(len(shares), 2)
                self.assertAlmostEqual(sum(shares), 1.0, places=9)
            if split:
                self.assertEqual(shares, [], "static shares are not measured")
        for other in outs[1:]:
            for name in outs[0]:
                self.assertEqual(outs[0][name].tolist(), other[name].tolist(), name)

    def test_solvers_agree_to_their_tolerance(self):
        # The three solvers stop at the same relative residual (1e-8); the pressure they return can differ by
        # up to the condition number times that (about 1e3 x 1e-8 for these systems), so 50 steps of the dam
        # break must give sensor series that agree to 1e-5 of each series' scale (seen: 7e-9).
        # the dam break with two pressure probes inside the collapsing column, where the pressure is large
        case = os.path.join(self.tmp, "probes.toml")
        with open(DAM) as f, open(case, "w") as g:
            g.write(f.read())
            for name, y in (("p_column_bottom", 0.016), ("p_column_middle", 0.1)):
                g.write(f'\n[[sensor]]\nname = "{name}"\ntype = "pressure"\nposition = [0.07, {y}]\n'
                        'radius = 0.0073\n')
        outs = {}
        for solver in ("cg-two-level", "cg-jacobi", "eigen-cg-jacobi"):
            out = os.path.join(self.tmp, solver)
            r = mps("run", case, "--out", out, "--quiet", "--set", "time.end=0.015", "--set",
                    "output.snapshots=false", "--set", f'pressure.solver="{solver}"')
            self.assertEqual(r.returncode, 0, r.stderr)
            outs[solver] = mps_results.read_sensors(out)
            with open(os.path.join(out, "summary.json")) as f:
                coarse = json.load(f)["ppe"]["coarse"]
            steps = 50  # 0.015 s at 3e-4 s
            if solver == "cg-two-level":  # every solve has a coarse level, factorised at least every 10 solves
                self.assertEqual(coarse["solves"], steps, coarse)
                self.assertGreaterEqual(coarse["factorisations"], steps // 10, coarse)
                self.assertGreater(coarse["mean_aggregates"], 10, coarse)
            else:
                self.assertEqual(coarse["solves"], 0, coarse)
        reference = outs["eigen-cg-jacobi"]
        for solver in ("cg-two-level", "cg-jacobi"):
            for name in reference:
                if name == "t":
                    continue
                scale = max(1e-12, float(abs(reference[name]).max()))
                worst = float(abs(outs[solver][name] - reference[name]).max())
                self.assertLess(worst, 1e-5 * scale, f"{solver} {name}: {worst} against a scale of {scale}")
        # the probes do read the solved pressure, and the solvers did not return identical bits: the check bites
        self.assertGreater(float(reference["p_column_bottom"].max()), 1000.0)
        self.assertTrue(any(float(abs(outs[s]["p_column_bottom"] - reference["p_column_bottom"]).max()) > 0
                            for s in ("cg-two-level", "cg-jacobi")))


if __name__ == "__main__":
    unittest.main(verbosity=2)
