#!/usr/bin/python3
"""exercises: write the student copy of ris, and check that it teaches.

docs/exercises.md is the convention, for students (above its marker line: the student README)
and instructors (below it). In short: a region is the solution of one exercise between
`// BEGIN EXERCISE [chNN/]name` and `// END EXERCISE` inside a function body; a TEST_CASE tagged
[exercise][chNN][ex_<name>] covers it; docs/exercise_order.txt gives the order of the exercises
and what each needs; tests/exercise_mutants/<region>.txt holds wrong solutions its tests must
catch. The parts:
  exercise_regions.py  regions and tests, read from the tree
  exercise_course.py   the order, and the lists generated from it (READMEs, decks)
  exercise_mutants.py  the wrong solutions
  exercise_leaks.py    no solution outside its region: the copy is searched for a region's lines
  exercise_copy.py     writing the copy without losing a student's work
  exercise_expected.py the expected result of each chapter README's example command (--measure)
  exercise_checks.py   building the copy in variants: --check, --check-each, --check-alone,
                       --check-mutants
  exercise_selftest.py the tool's own tests (--self-test)

MODES
  (default)        write the copy to --out (default out/exercises); refused when the copy there
                   holds edits (they are listed) unless --force (overwrite) or --update (bring
                   the new stubs, tests and READMEs, keep the edited regions)
  --lint           static checks of the reference tree only (no copy, no build)
  --sync           write the generated exercise lists of the chapter READMEs and decks
  --measure        run each chapter README's check-by-eye command (--bin, default build/bin) and
                   write the result it gives
  --check, --check-each, --check-alone, --check-mutants   build and prove (exercise_checks.py);
                   they combine, in that order, and leave the student copy behind
  --self-test      the tool's own tests on small synthetic trees (run by CTest)
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import exercise_checks as checks  # noqa: E402
from exercise_copy import copy_edits, write_copy  # noqa: E402
from exercise_course import ctest_command_errors, read_course, sync_docs, tag_errors  # noqa: E402
from exercise_expected import block_errors, measure  # noqa: E402
from exercise_leaks import leak_errors  # noqa: E402
from exercise_mutants import read_mutants  # noqa: E402
from exercise_regions import (chapter_dir, chapters_in_tree, coverage_errors,  # noqa: E402
                              scan_tests, scan_tree, tracked_files)


def lint_table(regions, tests, course, mutants):
    rows = [[r.name, r.chapter, r.where(), ", ".join(course.by_name()[r.exercise].needs)
             if r.exercise in course.by_name() else "?",
             len([t for t in tests if t.covers(r)]), len(mutants.get(r.name, []))]
            for r in sorted(regions, key=course.position)]
    checks.print_table(rows, ["region", "chapter", "where", "needs", "tests", "mutants"])


def main(argv=None):
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description="Write the student copy of ris (exercise "
                                     "regions stubbed) and check that its tests teach.")
    parser.add_argument("--root", default=here, help="the reference tree (default: this checkout)")
    parser.add_argument("--out", help="where the copy goes (default ROOT/out/exercises)")
    parser.add_argument("--lint", action="store_true", help="static checks only, write nothing")
    parser.add_argument("--sync", action="store_true",
                        help="write the exercise lists of the chapter READMEs and the decks")
    parser.add_argument("--measure", action="store_true",
                        help="run each chapter README's check-by-eye command and write its result")
    parser.add_argument("--bin", help="the chapter programs for --measure (default ROOT/build/bin)")
    parser.add_argument("--force", action="store_true",
                        help="overwrite a copy whose regions or files were edited")
    parser.add_argument("--update", action="store_true",
                        help="bring new stubs, tests and READMEs into the copy, keep its edits")
    parser.add_argument("--check", action="store_true",
                        help="build the copy and require every [exercise] test to fail in it")
    parser.add_argument("--check-each", action="store_true",
                        help="stub one region at a time and require its tests to fail")
    parser.add_argument("--check-alone", action="store_true",
                        help="solve one exercise at a time (with its needs) and require its "
                             "tests to pass; then each chapter label with the earlier chapters")
    parser.add_argument("--check-mutants", action="store_true",
                        help="put each wrong solution of tests/exercise_mutants/ into the "
                             "reference copy and require its region's tests to fail")
    parser.add_argument("--self-test", action="store_true", help="test this tool itself")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2,
                        help="parallel build and test jobs (default: all cores)")
    args = parser.parse_args(argv)
    if args.self_test:
        import exercise_selftest
        return exercise_selftest.self_test()
    checking = args.check or args.check_each or args.check_alone or args.check_mutants
    if args.force and args.update:
        parser.error("--force overwrites the edits that --update keeps: give one of them")
    if args.update and checking:
        parser.error("--update writes a student's copy; the checks write variants of it")
    root = os.path.abspath(args.root)
    args.out = os.path.abspath(args.out or os.path.join(root, "out", "exercises"))
    if os.path.commonpath([root, args.out]) == args.out:
        sys.exit(f"exercises: --out {args.out} would overwrite the reference tree {root}")
    files = tracked_files(root)
    if os.path.commonpath([root, args.out]) == root:
        rel = os.path.relpath(args.out, root).replace(os.sep, "/") + "/"
        if any(p.startswith(rel) for p in files):
            sys.exit(f"exercises: --out {args.out} holds files that git tracks")
    scan = scan_tree(root, files)
    tests = scan_tests(root, files)
    course = read_course(root, scan.regions)
    mutants, mutant_errors = read_mutants(root, files, scan.regions)
    stale, doc_problems = sync_docs(root, files, course) if not course.errors else ({}, [])
    readmes = {ch: f"{chapter_dir(root, ch)}/README.md"
               for ch in sorted({r.chapter for r in scan.regions}) if chapter_dir(root, ch)}
    if args.measure:
        for path, text in sorted(measure(args.bin or os.path.join(root, "build", "bin"), root,
                                         readmes).items()):
            with open(os.path.join(root, path), "w", encoding="utf-8") as f:
                f.write(text)
            print(f"exercises: measured the check-by-eye block of {path}")
    if args.sync:
        for path, text in sorted(stale.items()):
            with open(os.path.join(root, path), "w", encoding="utf-8") as f:
                f.write(text)
            print(f"exercises: wrote the exercise list of {path}")
        stale = {}
    errors = coverage_errors(scan.regions, tests, chapters_in_tree(files)) + course.errors + \
        mutant_errors + doc_problems + ctest_command_errors(root, files) + \
        block_errors(root, files, readmes) + tag_errors(course, tests) + \
        leak_errors(root, files, scan.regions) + \
        [f"{p}: its generated exercise list is stale: run ./ris exercises --sync" for p in stale]
    for e in scan.errors + errors:
        print(f"error: {e}", file=sys.stderr)
    if scan.errors:
        sys.exit(f"exercises: {len(scan.errors)} marker errors in {root}: no copy written")
    if args.lint or args.sync or args.measure:
        lint_table(scan.regions, tests, course, mutants)
        print(f"{len(scan.regions)} regions, {len(course.exercises)} exercises, "
              f"{sum(len(m) for m in mutants.values())} mutants, {len(errors)} errors")
        return 1 if errors else 0
    if course.errors:
        sys.exit(f"exercises: {ORDER_ERRORS}")
    edits = copy_edits(args.out)
    if edits.state is None and os.path.isdir(args.out) and \
            any(n != "build" for n in os.listdir(args.out)) and not args.force:
        old = os.path.isfile(os.path.join(args.out, ".exercises-manifest"))
        why = "was written by an older version of this tool, which kept no record of what it " \
              "wrote (so edits cannot be told apart)" if old else \
              "is not a student copy written by this tool (no .exercises-state.json)"
        sys.exit(f"exercises: {args.out} {why}; give --force to write over it")
    if edits.any() and not (args.force or args.update):
        print(f"exercises: the copy in {args.out} was edited:", file=sys.stderr)
        print("\n".join(edits.describe()), file=sys.stderr)
        sys.exit("exercises: nothing written. --update brings the new stubs, tests and READMEs "
                 "and keeps these edits; --force overwrites them")
    failures = []
    if checking:
        log = os.path.join(args.out, "build", "exercises.log")
        os.makedirs(os.path.dirname(log), exist_ok=True)
        open(log, "w", encoding="utf-8").close()
        ctx = checks.Context(root, args.out, files, scan.regions, tests, course, mutants,
                             args.jobs, log)
        for flag, check in ((args.check, checks.check_all_stubbed),
                            (args.check_each, checks.check_each),
                            (args.check_alone, checks.check_alone),
                            (args.check_mutants, checks.check_mutants)):
            if flag:
                failures += check(ctx)
        print(f"(log of the builds and test runs: {log})")
        edits = None
    writer = write_copy(root, args.out, files, scan.regions, course, tests,
                        edits=edits if args.update else None)
    for note in writer.notes:
        print(f"exercises: {note}")
    kept = f", {len(edits.regions)} edited regions kept" if args.update and edits else ""
    print(f"exercises: the student copy is in {args.out} ({len(scan.regions)} regions stubbed"
          f"{kept}; build it with ./ris build or cmake, without -Werror)")
    failures = errors + failures
    for f in failures:
        print(f"FAILED: {f}", file=sys.stderr)
    return 1 if failures else 0


ORDER_ERRORS = "docs/exercise_order.txt does not match the regions (errors above): no copy written"

if __name__ == "__main__":
    sys.exit(main())
