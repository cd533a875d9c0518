#!/usr/bin/env python3
"""scripts/results_page.py renders a study.csv between the page's markers and
keeps the rest of the page; a page without markers is bad input (exit 2)."""

import os
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                      "scripts", "results_page.py")

STUDY = """index,case,task,scheme,degree,knots,strategy,refine,status,converged,iterations,solve_time [s],case_time [s],objective [task units],complementarity_normal [m N],complementarity_friction [N m/s],max_eta.m [m],max_eta.rad [rad],max_eta.m_per_s [m/s],max_eta.rad_per_s [rad/s],replay_drift.m [m],replay_drift.rad [rad],replay_drift.m_per_s [m/s],replay_drift.rad_per_s [rad/s],knots_final,variables
0,a,block_move,trapezoidal,0,11,,none,Solve_Succeeded,true,3,0.01,0.2,12.4612,nan,nan,0.00125,nan,3.1e-17,nan,1e-9,nan,1e-9,nan,11,55
1,b,block_move,trapezoidal,0,21,,none,Solve_Succeeded,true,3,0.02,0.3,12.1153,nan,nan,0.00016,nan,2e-17,nan,1e-9,nan,1e-9,nan,21,105
"""


def run(page, *dirs):
    return subprocess.run([sys.executable, SCRIPT, "--page", page, *dirs],
                          capture_output=True, text=True)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        study = os.path.join(tmp, "study")
        os.makedirs(study)
        with open(os.path.join(study, "study.csv"), "w") as f:
            f.write(STUDY)
        page = os.path.join(tmp, "results.md")
        with open(page, "w") as f:
            f.write("# R\n\nbefore\n\n<!-- results_page.py: begin -->\nold\n"
                    "<!-- results_page.py: end -->\n\nafter\n")
        result = run(page, study)
        assert result.returncode == 0, result.stderr
        text = open(page).read()
        assert text.startswith("# R\n\nbefore\n"), text
        assert text.rstrip().endswith("after"), text
        assert "old" not in text, text
        assert "2 cases, 2 converged" in text, text
        # knots varies, task and scheme do not; eta columns with values only.
        assert "| knots | status | iterations |" in text, text
        assert "max_eta.rad" not in text, text
        assert "| 21 | Solve_Succeeded | 3 | 0.02 | 12.1 | 0.00016 |" in text, text
        with open(page, "w") as f:
            f.write("# no markers\n")
        result = run(page, study)
        assert result.returncode == 2, result.returncode
        assert "expected the marker lines" in result.stderr, result.stderr
    print("results_page_test: ok")


if __name__ == "__main__":
    main()
