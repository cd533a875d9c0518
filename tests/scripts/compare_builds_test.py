#!/usr/bin/env python3
"""compare_builds.py --seeds: with_seed writes a copy of a task file that
differs from it only in `[guess] seed` (replaced, added to [guess], or a
[guess] table added), and a bad --seeds list is a one-line error."""

import os
import subprocess
import sys
import tempfile
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
BENCHMARKS = os.path.join(HERE, "..", "..", "studies", "benchmarks")
sys.path.insert(0, BENCHMARKS)
import compare_builds  # noqa: E402


def parsed(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        # A shipped file: only the seed changes.
        shipped = compare_builds.task_file("gait")
        copy = compare_builds.with_seed("gait", 3, tmp)
        assert os.path.basename(copy) == "gait_seed3.toml", copy
        original, changed = parsed(shipped), parsed(copy)
        assert original["guess"]["seed"] == 1, original["guess"]
        assert changed["guess"]["seed"] == 3, changed["guess"]
        changed["guess"]["seed"] = 1
        assert changed == original
        # [guess] without a seed, followed by another table.
        no_seed = os.path.join(tmp, "no_seed.toml")
        with open(no_seed, "w") as f:
            f.write('name = "x"\n[guess]  # noise\nmethod = "linear"\n'
                    '[final]\npose = "standing"\n')
        table = parsed(compare_builds.with_seed(no_seed, 2, tmp))
        assert table["guess"] == {"method": "linear", "seed": 2}, table
        assert table["final"] == {"pose": "standing"}, table
        # No [guess] table at all.
        bare = os.path.join(tmp, "bare.toml")
        with open(bare, "w") as f:
            f.write('name = "y"\n')
        table = parsed(compare_builds.with_seed(bare, 4, tmp))
        assert table == {"name": "y", "guess": {"seed": 4}}, table
    result = subprocess.run(
        [sys.executable, os.path.join(BENCHMARKS, "compare_builds.py"),
         "--before", "/bin/true", "--after", "/bin/true", "--seeds", "1,a"],
        capture_output=True, text=True)
    assert result.returncode != 0, result
    assert result.stderr.strip() == (
        "--seeds: expected integers separated by commas, got '1,a'"), result
    print("compare_builds_test: ok")


if __name__ == "__main__":
    main()
