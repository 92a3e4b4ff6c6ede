"""exercise_checks: build the student copy in variants and prove that its tests teach.

  check        every region stubbed: every [exercise] test fails
  check_each   the reference passes; one region stubbed at a time: that region's tests fail
  check_alone  one exercise solved (with the exercises it declares it needs), every other region
               stubbed: its ex_ tests pass; then chapter by chapter, the regions of that chapter
               and the earlier ones solved: every test of the chapter's label passes
  check_mutants  the reference with one mutant (a plausible wrong solution) in one region at a
               time: the region's ex_ label fails

--check builds the student copy itself (the stubs as the student gets them). The other three
build one instrumented copy (exercise_copy.py): every region holds its solution, its stub and its
mutants, and the environment of the test run chooses among them (RIS_EXERCISE_STUBS: the regions
that act as stubs; RIS_EXERCISE_MUTANT: region:k). So they build once, whatever the number of
variants, and then only run tests. All use DIR/build (the copy's files are rewritten only when
their text changes, so going from one copy to the other rebuilds only what includes a region).
"""

import json
import os
import re
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass

from exercise_copy import write_copy
from exercise_regions import NAME


@dataclass
class Context:
    root: str
    out: str
    files: list
    regions: list
    tests: list
    course: object
    mutants: dict
    jobs: int
    log: str

    def write(self, stubbed=None, mutants=None):
        return write_copy(self.root, self.out, self.files, self.regions, self.course, self.tests,
                          stubbed, mutants)

    def instrumented(self):
        """Write and build the instrumented copy (once per run); its build directory."""
        if not getattr(self, "_instrumented", None):
            t0 = time.time()
            self.write(mutants=self.mutants)
            self._instrumented = build_copy(self)
            print(f"instrumented copy built in {time.time() - t0:.0f} s")
        return self._instrumented

    def run(self, labels, stubs=(), mutant=None):
        """Run the tests with these labels in the instrumented copy, the regions `stubs` acting as
        stubs and `mutant` (a Mutant) in place of its region's solution."""
        env = {"RIS_EXERCISE_STUBS": ",".join(sorted(stubs)),
               "RIS_EXERCISE_MUTANT": f"{mutant.region}:{mutant.number}" if mutant else ""}
        return run_ctest(self.instrumented(), label_regex(labels), self.jobs, self.log, env)


# ---------------------------------------------------------------- building and running the copy

def run(cmd, log, cwd=None, env=None):
    """Run a command, its output appended to the log file; returns the exit code. env: variables
    to set (on top of this process's environment)."""
    with open(log, "a", encoding="utf-8") as f:
        shown = " ".join(f"{k}={v}" for k, v in (env or {}).items() if v)
        f.write("$ " + (shown + " " if shown else "") + " ".join(cmd) + "\n")
        f.flush()
        full = dict(os.environ, **env) if env else None
        return subprocess.run(cmd, cwd=cwd, env=full, stdout=f,
                              stderr=subprocess.STDOUT).returncode


def build_copy(ctx):
    """Configure (once) and build the copy in DIR/build; the build directory."""
    build = os.path.join(ctx.out, "build")
    # RIS_LTO=OFF: the copy's chapter links need not optimise the core again (the tests' results
    # do not depend on it).
    cmd = ["cmake", "-S", ctx.out, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DRIS_WERROR=OFF",
           "-DRIS_LTO=OFF"]
    if not os.path.isfile(os.path.join(build, "CMakeCache.txt")) and shutil.which("ninja"):
        cmd += ["-G", "Ninja"]
    if run(cmd, ctx.log) != 0 or run(["cmake", "--build", build, "-j", str(ctx.jobs)], ctx.log):
        sys.exit(f"exercises: the copy in {ctx.out} does not build (a mutant that does not "
                 f"compile?); see {ctx.log}")
    return build


def ctest_labels(build):
    """CTest's own list of tests in the copy: {name: set(labels)}."""
    out = subprocess.run(["ctest", "--show-only=json-v1"], cwd=build, check=True,
                         capture_output=True, text=True).stdout
    tests = {}
    for t in json.loads(out).get("tests", []):
        labels = set()
        for prop in t.get("properties", []):
            if prop.get("name") == "LABELS":
                labels = set(prop.get("value", []))
        tests[t["name"]] = labels
    return tests


def run_ctest(build, label_regex, jobs, log, env=None):
    """Run the tests whose labels match; {name: (status, output)} with status run, fail, notrun."""
    junit = os.path.join(build, "exercises-junit.xml")
    if os.path.exists(junit):
        os.remove(junit)
    run(["ctest", "-L", label_regex, "-j", str(jobs), "--output-junit", junit], log, cwd=build,
        env=env)
    results = {}
    if os.path.isfile(junit):
        for case in ElementTree.parse(junit).getroot().iter("testcase"):
            results[case.get("name")] = (case.get("status"), case.findtext("system-out") or "")
    return results


def label_regex(labels):
    return "^(" + "|".join(sorted(labels)) + ")$"


STUB_MESSAGE_RE = re.compile(r"exercise ch\d\d (" + NAME + r"): not done")


def result_word(status, output, region=None):
    """How a test ended: 'fails (its stub)' when its output shows the region's own stub message,
    'fails (stub X)' when another region's stub stopped it first, plain 'fails' otherwise."""
    if status == "fail":
        stubs = sorted(set(STUB_MESSAGE_RE.findall(output)))
        if region is not None and region.name in stubs:
            return "fails (its stub)"
        return f"fails (stub {', '.join(stubs)})" if stubs else "fails"
    return {"run": "passes", "notrun": "NOT RUN"}.get(status, str(status).upper())


def print_table(rows, headers):
    widths = [max(len(str(x)) for x in col) for col in zip(headers, *rows)]
    for k, row in enumerate([headers] + rows):
        print("  ".join(str(x).ljust(w) for x, w in zip(row, widths)).rstrip())
        if k == 0:
            print("  ".join("-" * w for w in widths))
    sys.stdout.flush()


def unexpected(results, want, why, region=None):
    """A failure line for every test whose status is not `want` ('run': passed, 'fail')."""
    return [f"{n}: {result_word(status, output, region)} {why}"
            for n, (status, output) in sorted(results.items()) if status != want]


def words(results, region=None):
    return ", ".join(sorted({result_word(s, o, region) for s, o in results.values()})) or "no test"


# ---------------------------------------------------------------- --check

def check_all_stubbed(ctx):
    """Every [exercise] test fails in the copy with every region stubbed."""
    t0 = time.time()
    ctx.write()
    build = build_copy(ctx)
    t_build = time.time() - t0
    registered = ctest_labels(build)
    exercise_tests = sorted(n for n, labels in registered.items() if "exercise" in labels)
    results = run_ctest(build, "^exercise$", ctx.jobs, ctx.log)
    failures, rows = [], []
    for r in ctx.regions:
        names = [t.ctest_name for t in ctx.tests if t.covers(r)]
        seen = []
        for n in names:
            status, output = results.get(n, ("missing", ""))
            seen.append(result_word(status, output, r))
            if status != "fail":
                failures.append(f"{n} (region {r.name}): {seen[-1]} in the copy")
        rows.append([r.name, r.chapter, len(names), ", ".join(sorted(set(seen))) or "no test"])
    print_table(rows, ["region", "chapter", "tests", "result in the copy"])
    claimed = {t.ctest_name for t in ctx.tests if any(t.covers(r) for r in ctx.regions)}
    others = [n for n in exercise_tests if n not in claimed]
    if others:
        print("\n[exercise] tests that name no region (no [ex_...] tag); they must fail too:")
        for n in others:
            status, output = results.get(n, ("missing", ""))
            print(f"  {result_word(status, output)}: {n}")
            if status != "fail":
                failures.append(f"{n}: {result_word(status, output)} in the copy")
    static = {t.ctest_name for t in ctx.tests if "exercise" in t.tags}
    for n in sorted(static ^ set(exercise_tests)):
        why = "registered by CTest but not found in tests/" if n in registered else \
            "found in tests/ but not registered by CTest"
        failures.append(f"{n}: {why}")
    failing = sum(1 for n in exercise_tests if results.get(n, ("",))[0] == "fail")
    print(f"\n--check: {len(exercise_tests)} [exercise] tests, {failing} fail in the copy; write + "
          f"build {t_build:.0f} s, total {time.time() - t0:.0f} s")
    return failures


# ---------------------------------------------------------------- --check-each

def check_each(ctx):
    """Every [exercise] test passes in the reference; one region stubbed, its tests fail."""
    ctx.instrumented()
    t0 = time.time()
    failures, rows = [], []
    reference = ctx.run({"exercise"})
    failures += unexpected(reference, "run", "in the reference (it must pass)")
    print(f"reference: {len(reference)} [exercise] tests, "
          f"{sum(1 for s, _ in reference.values() if s == 'run')} pass ({time.time() - t0:.0f} s)")
    for r in ctx.regions:
        t1 = time.time()
        results = ctx.run({f"ex_{r.name}", f"ex_{r.exercise}"}, stubs={r.name})
        failures += unexpected(results, "fail", f"with only region {r.name} stubbed", r)
        if not results:
            failures.append(f"region {r.name}: no test ran with only it stubbed")
        rows.append([r.name, r.chapter, len(results), words(results, r),
                     f"{time.time() - t1:.0f} s"])
    print_table(rows, ["region", "chapter", "tests", "result, only it stubbed", "time"])
    print(f"\n--check-each: {len(ctx.regions)} regions in {time.time() - t0:.0f} s")
    return failures


# ---------------------------------------------------------------- --check-alone

def check_alone(ctx):
    """Each exercise on its own: solved with what it needs, every other region stubbed, its ex_
    tests pass. Then chapter by chapter: with the regions of that chapter and of every earlier
    one solved (the later ones stubbed), the chapter's label passes: it needs nothing later."""
    ctx.instrumented()
    t0 = time.time()
    failures, rows = [], []
    for e in ctx.course.exercises:
        t1 = time.time()
        solved = {e.name} | ctx.course.needs_closure(e.name)
        results = ctx.run(e.labels(), stubs={r.name for r in ctx.regions
                                             if r.exercise not in solved})
        failures += unexpected(results, "run", f"with only {e.name} (and what it needs: "
                                               f"{', '.join(e.needs) or 'nothing'}) solved")
        if not results:
            failures.append(f"exercise {e.name}: no test has its label")
        rows.append([e.name, e.chapter, ", ".join(e.needs) or "-", len(results), words(results),
                     f"{time.time() - t1:.0f} s"])
    print_table(rows, ["exercise", "chapter", "needs", "tests", "result, it alone solved",
                       "time"])
    rows = []
    for ch in sorted({r.chapter for r in ctx.regions}):
        t1 = time.time()
        results = ctx.run({ch}, stubs={r.name for r in ctx.regions if r.chapter > ch})
        failures += unexpected(results, "run", f"with the regions of {ch} and earlier solved, "
                                               f"the later ones stubbed")
        rows.append([ch, len(results), words(results), f"{time.time() - t1:.0f} s"])
    print()
    print_table(rows, ["chapter", "tests", "result, chapters up to it solved", "time"])
    print(f"\n--check-alone: {len(ctx.course.exercises)} exercises and {len(rows)} chapter labels "
          f"in {time.time() - t0:.0f} s")
    return failures


# ---------------------------------------------------------------- --check-mutants

def check_mutants(ctx):
    """Each mutant, in the copy where its exercise is solved alone (with what it needs, every other
    region stubbed: the student's situation), makes the region's ex_ label fail, and not merely by
    reaching another region's stub."""
    ctx.instrumented()
    t0 = time.time()
    failures, rows = [], []
    regions = sorted(ctx.regions, key=ctx.course.position)
    for r in regions:
        e = ctx.course.by_name()[r.exercise]
        solved = {e.name} | ctx.course.needs_closure(e.name)
        stubs = {x.name for x in ctx.regions if x.exercise not in solved}
        for m in ctx.mutants.get(r.name, []):
            t1 = time.time()
            results = ctx.run(e.labels(), stubs=stubs, mutant=m)
            caught = [n for n, (s, o) in results.items()
                      if s == "fail" and not (set(STUB_MESSAGE_RE.findall(o)) - {r.name})]
            if not caught:
                failures.append(f"{m.where}: mutant {m.label()} ({m.description}) passes "
                                f"`ctest -L ex_{e.name}`: its tests do not catch it")
            rows.append([m.label(), m.description[:70], f"{len(caught)}/{len(results)}",
                         "caught" if caught else "SURVIVES", f"{time.time() - t1:.0f} s"])
    print_table(rows, ["mutant", "the mistake", "failing", "result", "time"])
    print(f"\n--check-mutants: {len(rows)} mutants of {len(regions)} regions in "
          f"{time.time() - t0:.0f} s")
    return failures
