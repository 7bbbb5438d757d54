#!/usr/bin/python3
"""Runs one validation script from a copy of the repository in a fresh temporary folder, with nothing beside it:
what a user's clone has. The copy holds the files git tracks (and the new ones it does not
ignore); the solver is the one given with --mps. Usage:
    in_clean_copy.py NAME [arguments of tests/validation/NAME/check.py]
"""
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def project_files():
    """The repository's files as a clone has them: git's tracked and unignored files, or (outside a git checkout)
    every file but the build, run and study folders."""
    try:
        listed = subprocess.run(["git", "-C", ROOT, "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
                                capture_output=True, check=True).stdout.decode().split("\0")
        return [f for f in listed if f and os.path.isfile(os.path.join(ROOT, f))]
    except (OSError, subprocess.CalledProcessError):
        skip = {".git", "build", "runs", "studies"}
        files = []
        for folder, dirs, names in os.walk(ROOT):
            dirs[:] = [d for d in dirs if not (folder == ROOT and d in skip)]
            files += [os.path.relpath(os.path.join(folder, n), ROOT) for n in names]
        return files


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    name, arguments = sys.argv[1], sys.argv[2:]
    with tempfile.TemporaryDirectory(prefix="mps_clean_copy_") as tmp:
        copy = os.path.join(tmp, "mps")
        for f in project_files():
            os.makedirs(os.path.dirname(os.path.join(copy, f)), exist_ok=True)
            shutil.copy2(os.path.join(ROOT, f), os.path.join(copy, f))
        assert os.listdir(tmp) == ["mps"], "the copy must have nothing beside it"
        script = os.path.join(copy, "tests", "validation", name, "check.py")
        print(f"running {os.path.relpath(script, copy)} from a copy of the repository in {copy}", flush=True)
        done = subprocess.run([sys.executable, script, *arguments], cwd=copy)
        sys.exit(done.returncode)


if __name__ == "__main__":
    main()
