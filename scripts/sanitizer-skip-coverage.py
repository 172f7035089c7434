#!/usr/bin/env python3
"""Checks the sanitizer tree's skip list (NRG_SANITIZER_SKIPPED_TESTS in tests/CMakeLists.txt).

Builds a gcov tree (gcc --coverage, -O1), runs every test but the skipped ones, then the skipped
ones alone, and lists the lines of src/ and apps/ that only the skipped tests reach. Exit status 0
when there are none, 1 when there are (each is printed), 2 when a step fails.

    scripts/sanitizer-skip-coverage.py [--build DIR] [--jobs N]

About 15 minutes on 2 cores (8 to build, 1 for the kept tests, 6 for the skipped ones).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def skipped_tests():
    text = open(os.path.join(ROOT, "tests", "CMakeLists.txt"), encoding="utf-8").read()
    m = re.search(r"set\(NRG_SANITIZER_SKIPPED_TESTS\s+(.*?)\)", text, re.S)
    if not m:
        sys.exit("sanitizer-skip-coverage: no NRG_SANITIZER_SKIPPED_TESTS list in tests/CMakeLists.txt")
    return m.group(1).split()


def run(cmd, **kw):
    r = subprocess.run(cmd, **kw)
    if r.returncode != 0:
        print(f"sanitizer-skip-coverage: {' '.join(cmd)} failed ({r.returncode})", file=sys.stderr)
        sys.exit(2)


def clear_counters(build):
    for d, _, files in os.walk(build):
        for f in files:
            if f.endswith(".gcda"):
                os.remove(os.path.join(d, f))


def reached_lines(build):
    """(path relative to the repository, line) for every line of src/ and apps/ run at least once."""
    lines = set()
    for d, _, files in os.walk(build):
        for f in files:
            if not f.endswith(".gcda"):
                continue
            r = subprocess.run(["gcov", "--json-format", "--stdout", os.path.join(d, f)], cwd=d,
                               capture_output=True, text=True, check=False)
            for out in r.stdout.splitlines():
                if not out.startswith("{"):
                    continue
                report = json.loads(out)
                for src in report.get("files", []):
                    path = os.path.normpath(os.path.join(report.get("current_working_directory", d), src["file"]))
                    rel = os.path.relpath(path, ROOT)
                    if rel.startswith("src/") or rel.startswith("apps/"):
                        lines.update((rel, ln["line_number"]) for ln in src["lines"] if ln["count"] > 0)
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "coverage"), help="the gcov build tree")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    args = ap.parse_args()
    if args.jobs < 1:
        ap.error("--jobs must be at least 1")
    if shutil.which("gcov") is None:
        sys.exit("sanitizer-skip-coverage: gcov is missing (Debian package gcc)")
    skipped = skipped_tests()
    run(["cmake", "-S", ROOT, "-B", args.build, "-DCMAKE_BUILD_TYPE=RelWithDebInfo",
         "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g0 -DNDEBUG --coverage", "-DCMAKE_EXE_LINKER_FLAGS=--coverage",
         "-DNRG_WERROR=OFF", "-DNRG_BUILD_BENCH=OFF", "-DNRG_BUILD_PYTHON=OFF", "-DNRG_BUILD_VIEWER=ON",
         "-DNRG_WITH_MPI=OFF", "-DNRG_SANITIZE=OFF"], stdout=subprocess.DEVNULL)
    clear_counters(args.build)  # a rebuilt object's old counters no longer match it
    run(["cmake", "--build", args.build, "-j", str(args.jobs)], stdout=subprocess.DEVNULL)
    names = "|".join(re.escape(t) for t in skipped)
    ctest = ["ctest", "--test-dir", args.build, "-j", str(args.jobs), "--output-on-failure"]
    clear_counters(args.build)
    run(ctest + ["-E", f"^({names}|viewer_browser)$"], stdout=subprocess.DEVNULL)  # the browser: not in that tree
    kept = reached_lines(args.build)
    clear_counters(args.build)
    run(ctest + ["-R", f"^({names})$"], stdout=subprocess.DEVNULL)
    only = sorted(reached_lines(args.build) - kept)
    print(f"sanitizer-skip-coverage: {len(skipped)} skipped tests; the others reach {len(kept)} lines")
    for path, line in only:
        print(f"  only the skipped tests reach {path}:{line}")
    if only:
        print(f"sanitizer-skip-coverage: {len(only)} lines would go unsanitized; keep the test that reaches them")
        return 1
    print("sanitizer-skip-coverage: every line the skipped tests reach is reached by the others")
    return 0


if __name__ == "__main__":
    sys.exit(main())
