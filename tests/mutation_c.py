"""Mutation testing of the compiled exact FK (src/cablefk/physics/_exactfk.c) through the
differential test (tests/test_exact_differential.py with its full sweep), which mutmut cannot do (it
mutates Python only). Run by ``make mutation-c``; docs/mutation.md reports the result.

Each mutant is one hand-written text replacement of the C source (realistic slips: a wrong
distance, comparison or sign, an off-by-one, a setting not passed), compiled with the flags of
setup.py into a copy of ``src/`` in a temporary folder that is put first on ``PYTHONPATH``, so
the worktree's own build is never touched. A mutant is *killed* when the differential test
fails (or the build fails: reported apart), *survives* otherwise.

    .venv/bin/python tests/mutation_c.py [NAME ...]    # all, or the named mutants
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SOURCE = REPO / "src" / "cablefk" / "physics" / "_exactfk.c"
TESTS = ["tests/test_exact_differential.py"]
#: The fast tier and the full sweep (marker ``sweep``, ~45 s): some mutants show only on the
#: sweep's thousands of plain random queries (the sign of the taut guess), and a killed
#: mutant stops at its first failing test (``-x``), so only survivors pay for the sweep.
SELECTION = "not slow or sweep"

#: name -> (original text, mutated text); each original must occur exactly once.
MUTANTS: dict[str, tuple[str, str]] = {
    "trust_on_agreement_distance": (  # the planted bug of issue 24
        "return sqrt(de) <= S->trust_c", "return sqrt(dc) <= S->trust_c"),
    "trust_angle_skipped": (
        "(!a->strict || rotation_between(Re, a->R) <= S->trust_w)", "1"),
    "agree_position_ignored": (
        "if (sqrt(dc) > S->agree_c || (!neutral && dw > S->agree_w)) return 0;",
        "if (!neutral && dw > S->agree_w) return 0;"),
    "agree_angle_for_neutral_too": (
        "(!neutral && dw > S->agree_w)", "(dw > S->agree_w)"),
    "corroborated_without_second_start": (
        "if (!accepted(S, a) || !accepted(S, b)) return 0;", "if (!accepted(S, a)) return 0;"),
    "guards_one_fewer": ("for (int s = 2; s < k; s++) {", "for (int s = 2; s < k - 1; s++) {"),
    "height_tie_sign": ("f[s].c[2] <= zbest + S->height_tie", "f[s].c[2] <= zbest - S->height_tie"),
    "lowest_sort_reversed": ("if (zj < zi || (zj == zi && order[j] < order[i]))",
                             "if (zj > zi || (zj == zi && order[j] < order[i]))"),
    "taut_guess_sign": ("guess[i] = rho[i] >= L[i] - S->taut_guess;",
                        "guess[i] = rho[i] >= L[i] + S->taut_guess;"),
    "settler_start_not_level": ("starts[k][3] = starts[k][4] = starts[k][5] = 0.0;",
                                "memcpy(starts[k] + 3, e + 3, 3 * sizeof(double));"),
    "retry_skipped": ("refine_kkt(S, starts[1], L, settler, S->retry_iters, &f[0], &f[1]);",
                      ";"),
    "drop_least_negative": ("(drop < 0 || lam[i] < lam[drop])", "(drop < 0 || lam[i] > lam[drop])"),
    "add_tolerance_sign": ("rho[i] > L[i] + 1e-10 &&", "rho[i] > L[i] - 1e-10 &&"),
    "second_order_largest_eigenvalue": ("*ok = ev[0] >= -1e-8", "*ok = ev[k - 1] >= -1e-8"),
    "strict_threshold_unscaled": ("*strict = ev[0] > 1e-6 * big;", "*strict = ev[0] > 1e-6;"),
    "loaded_tension_unscaled": ("ld[i] = b->active[i] && b->lam[i] > tol_t;",
                                "ld[i] = b->active[i] && b->lam[i] > 1e-9;"),
    "step_cap_by_position_only": (
        "double over = nc / S->step_c > nw / S->step_w ? nc / S->step_c : nw / S->step_w;",
        "double over = nc / S->step_c;"),
    "newton_weight_sign": ("double s = (j == 2) ? S->weight : 0.0;",
                           "double s = (j == 2) ? -S->weight : 0.0;"),
    "outer_ball_radius_without_arm": ("rad[i] = L[i] + S->barm[i];", "rad[i] = L[i];"),
    "neutral_representative_skipped": ("if (neutral) neutral_representative(S, pose, L, ten, ld);",
                                       ";"),
}


def _build(source: Path, target: Path) -> subprocess.CompletedProcess:
    """Compile ``source`` into the extension ``target`` with setup.py's flags."""
    import numpy

    cmd = ["gcc", "-shared", "-fPIC", "-O3", "-std=gnu11", "-fno-math-errno",
           f"-I{sysconfig.get_paths()['include']}", f"-I{numpy.get_include()}", str(source),
           "-o", str(target), "-lm"]
    return subprocess.run(cmd, capture_output=True, text=True, check=False)


def main(names: list[str]) -> int:
    original = SOURCE.read_text()
    chosen = names or list(MUTANTS)
    with tempfile.TemporaryDirectory(prefix="cablefk-mutation-c-") as tmp:
        src = Path(tmp) / "src"
        shutil.copytree(REPO / "src", src, ignore=shutil.ignore_patterns("__pycache__"))
        (ext,) = (src / "cablefk" / "physics").glob("_exactfk*.so")
        env = dict(os.environ, PYTHONPATH=str(src), OMP_NUM_THREADS="1",
                   OPENBLAS_NUM_THREADS="1")
        killed = 0
        for name in ["(unmutated)", *chosen]:
            old, new = MUTANTS.get(name, ("", ""))
            if name in MUTANTS and original.count(old) != 1:
                print(f"{name}: original text found {original.count(old)} times", flush=True)
                return 2
            mutated = Path(tmp) / "_exactfk.c"
            mutated.write_text(original.replace(old, new) if old else original)
            t0 = time.perf_counter()
            built = _build(mutated, ext)
            if built.returncode != 0:
                print(f"{name:40s} build failed", flush=True)
                continue
            run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-m", SELECTION,
                                  "-p", "no:cacheprovider", "-o", "addopts=", *TESTS],
                                 cwd=REPO, env=env, capture_output=True, text=True, check=False)
            first = next((ln for ln in run.stdout.splitlines() if ln.startswith("FAILED")), "")
            if not old:  # the baseline must pass, or no verdict below means anything
                if run.returncode != 0:
                    print(f"the unmutated build fails the tests: {first}", flush=True)
                    return 2
                print(f"{name:40s} passes   {time.perf_counter() - t0:5.1f} s", flush=True)
                continue
            verdict = "killed" if run.returncode != 0 else "SURVIVED"
            killed += run.returncode != 0
            print(f"{name:40s} {verdict:9s} {time.perf_counter() - t0:5.1f} s  {first}",
                  flush=True)
        print(f"C kernel: {killed} / {len(chosen)} mutants killed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
