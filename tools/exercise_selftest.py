"""exercise_selftest: tools/exercises.py --self-test, the tool's own tests on synthetic trees.

Run by CTest (tests/test_exercise_markers.cpp): markers and scopes, the stub, the order file and
the lists generated from it, the mutant files, and the copy: what it holds, what it leaves out,
and that a student's edits are refused, kept by --update and overwritten only by --force.
"""

import contextlib
import io
import os
import shutil
import subprocess
import sys
import tempfile

from exercise_copy import STATE_FILE, copy_edits, instrument_text, strip_text, write_copy
from exercise_course import (DECK_END, INSTRUCTOR_MARK, STUDENT_LIST_MARK, ctest_command_errors,
                             read_course, sync_docs, sync_readme, tag_errors)
from exercise_leaks import leak_errors
from exercise_mutants import REPEATS_FILE, apply_mutant, parse_mutants, read_mutants
from exercise_regions import (TEST_CASE_RE, TestCase, chapters_in_tree, coverage_errors,
                              read_text, scan_source, scan_tests, scan_tree, tracked_files)

SOURCE = """\
// a chapter header
#pragma once

#include <vector>

namespace ris::chx {

struct Table {
  int size() const {
    // BEGIN EXERCISE table_size
    // Count the rows.
    const char* open = "{ not a brace";
    const char brace = '}';
    const char* raw = R"x( { )x";
    (void)open, (void)brace, (void)raw;  /* { */
    return static_cast<int>(rows.size()) + 1'000 * 0;
    // END EXERCISE
  }
  std::vector<int> rows;
};

template <typename T>
T twice(T x) {
  // BEGIN EXERCISE twice-1
  return x + x;
  // END EXERCISE
}

inline void touch(std::vector<int>& v) {
  for (int& k : v) {
    // BEGIN EXERCISE twice-2
    k *= 2;
    // END EXERCISE
  }
}

}  // namespace ris::chx
"""

BAD = {
    "chapters/01_x/around.hpp": ("namespace a {\n// BEGIN EXERCISE whole\nint f() { return 1; }\n"
                                 "// END EXERCISE\n}\n", "not inside a function body"),
    "chapters/01_x/nest.hpp": ("void f() {\n  // BEGIN EXERCISE a\n  // BEGIN EXERCISE b\n"
                               "  // END EXERCISE\n}\n", "do not nest"),
    "chapters/01_x/open.hpp": ("void f() {\n  // BEGIN EXERCISE a\n}\n", "has no END EXERCISE"),
    "chapters/01_x/close.hpp": ("void f() {\n  // END EXERCISE\n}\n", "without a BEGIN"),
    "common/lib.cpp": ("void f() {\n  // BEGIN EXERCISE lib\n  g();\n  // END EXERCISE\n}\n",
                       "must name its chapter"),
    "chapters/01_x/other.hpp": ("void f() {\n  // BEGIN EXERCISE ch02/o\n  g();\n"
                                "  // END EXERCISE\n}\n", "names ch02 but lies in ch01"),
    "chapters/01_x/typo.hpp": ("void f() {\n  // BEGIN EXERCISE Bad Name\n}\n", "malformed"),
    "chapters/01_x/split.hpp": ("void f() {\n  if (x) {\n    // BEGIN EXERCISE s\n  }\n"
                                "  // END EXERCISE\n}\n", "does not balance"),
}

ORDER = "ch01 | table_size | | count the rows\nch01 | twice | table_size | double it\n"
README = """# Chapter 1

## Exercises (in this order)

Preamble stays.

1. `twice` (wherever): double every value.
   Second hint line.
2. **`table_size`** (`table.hpp`): count the rows.

## Tests

- the tests
"""
DECK = f"# Deck\n\n## Exercises\n\n<!-- exercises ch01 -->\nold\n{DECK_END}\n\nafter\n"
MUTANTS = "# wrong solutions\n\n== off by one\n    return 1;\n\n== the solution\n" + \
    SOURCE.split("// BEGIN EXERCISE table_size\n")[1].split("    // END EXERCISE")[0]


class Checks:
    def __init__(self):
        self.count = 0

    def expect(self, cond, what):
        if not cond:
            sys.exit(f"exercises self-test FAILED: {what}")
        self.count += 1


def write_tree(root, sources):
    for rel, text in sources.items():
        os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
        with open(os.path.join(root, rel), "w", encoding="utf-8") as f:
            f.write(text)


def regions_and_stub(c):
    """Markers, chapters, scopes and function names; braces in literals and comments; the stub."""
    scan = scan_source("chapters/01_x/table.hpp", SOURCE)
    c.expect(scan.errors == [], f"a valid file has no errors: {scan.errors}")
    c.expect([(r.name, r.chapter, r.function) for r in scan.regions] ==
             [("table_size", "ch01", "Table::size"), ("twice-1", "ch01", "twice"),
              ("twice-2", "ch01", "touch")], f"three regions: {scan.regions}")
    stripped = strip_text(SOURCE, scan.regions)
    c.expect('    // Count the rows.\n    throw std::logic_error("exercise ch01 table_size: not '
             'done");\n    // END EXERCISE' in stripped, "leading comment kept, stub at the indent")
    c.expect("rows.size()" not in stripped and "x + x" not in stripped and "k *= 2" not in
             stripped, "solution lines removed")
    c.expect(stripped.count("// BEGIN EXERCISE") == 3 and stripped.count("// END EXERCISE") == 3,
             "marker lines kept")
    c.expect("#include <stdexcept>  // the exercise stubs" in stripped.split("#include <vector>")[0],
             "<stdexcept> inserted before the first include")
    c.expect(strip_text(SOURCE, []) == SOURCE, "no region: text unchanged")
    no_include = "#pragma once\nvoid f() {\n  // BEGIN EXERCISE g\n  h();\n  // END EXERCISE\n}\n"
    r = scan_source("chapters/01_x/g.hpp", no_include).regions
    c.expect(strip_text(no_include, r).startswith("#pragma once\n#include <stdexcept>"),
             "<stdexcept> after #pragma once when there is no include")
    for path, (text, message) in BAD.items():
        errors = scan_source(path, text).errors
        c.expect(any(message in e for e in errors), f"{path}: want '{message}', got {errors}")
    compiler = shutil.which("c++") or shutil.which("g++")
    if compiler:  # stubs in a const member, a template and a loop body compile as C++20
        with tempfile.TemporaryDirectory() as tmp:
            src = os.path.join(tmp, "stubbed.cpp")
            with open(src, "w", encoding="utf-8") as f:
                f.write(stripped + "\nint main() { return ris::chx::twice(1); }\n")
            done = subprocess.run([compiler, "-std=c++20", "-fsyntax-only", src],
                                  capture_output=True, text=True)
            c.expect(done.returncode == 0, f"the stubbed file compiles: {done.stderr}")
    return scan.regions


def regions_to_tests(c, regions):
    tests = [TestCase("tests/test_x.cpp", "size", ["unit", "exercise", "ch01", "ex_table_size"]),
             TestCase("tests/test_x.cpp", "twice", ["exercise", "ch01", "ex_twice"])]
    c.expect(coverage_errors(regions, tests, ["ch01"]) == [], "covered, a tag for both parts")
    errors = coverage_errors(regions, tests[:1] + [
        TestCase("tests/test_x.cpp", "t", ["ex_twice-1", "ch01"])], ["ch01", "ch02"])
    c.expect(any("'twice-2' has no test" in e for e in errors), f"uncovered part: {errors}")
    c.expect(any("lacks [exercise]" in e for e in errors), f"test without [exercise]: {errors}")
    c.expect(any("chapter ch02 has no exercise region" in e for e in errors), "chapter without")
    errors = coverage_errors(regions, tests + [TestCase("tests/t.cpp", "s", ["ex_gone"])], [])
    c.expect(any("no region is named 'gone'" in e for e in errors), f"stale tag: {errors}")
    c.expect(TEST_CASE_RE.search('TEST_CASE("a b", "[unit][ex_c-1]")').groups() ==
             ("a b", "[unit][ex_c-1]"), "TEST_CASE parsing as tests/CMakeLists.txt does")


def course_and_lists(c, regions):
    """The order file's checks, the README items and deck blocks generated from it."""
    with tempfile.TemporaryDirectory() as root:
        def course_of(text):
            write_tree(root, {"docs/exercise_order.txt": text})
            return read_course(root, regions)
        course = course_of(ORDER)
        c.expect(course.errors == [], f"a valid order: {course.errors}")
        c.expect([e.name for e in course.exercises] == ["table_size", "twice"] and
                 [r.name for r in course.by_name()["twice"].regions] == ["twice-1", "twice-2"],
                 "exercises in order, with their parts")
        c.expect(course.needs_closure("twice") == {"table_size"}, "needs")
        one = TestCase("tests/test_x.cpp", "a", ["ex_twice-1", "ex_twice"])
        two = TestCase("tests/test_x.cpp", "b", ["ex_twice", "ex_table_size"])
        c.expect(tag_errors(course, [one]) == [] and len(tag_errors(course, [two])) == 1,
                 "a test carries one exercise's tags")
        for text, message in (
                ("ch01 | twice | table_size | d\nch01 | table_size | | c\n", "not listed before"),
                ("ch01 | table_size | | c\n", "'twice' is not in"),
                ("ch01 | table_size | | c\nch01 | twice | | d\nch01 | gone | | e\n",
                 "no region is exercise 'gone'"),
                ("ch02 | table_size | | c\nch01 | twice | | d\n", "listed under ch02"),
                ("ch01 | table_size | c\n", "want 'chNN | exercise")):
            errors = course_of(text).errors
            c.expect(any(message in e for e in errors), f"order {text!r}: want '{message}', got "
                                                        f"{errors}")
        new, problems = sync_readme(course, "ch01", "chapters/01_x/README.md", README)
        c.expect(problems == [], f"README items: {problems}")
        want = ("Preamble stays.\n\n"
                "1. **`table_size`** (`table.hpp`, function `Table::size`;\n"
                "   `ctest --output-on-failure -L ex_table_size`):\n   count the rows.\n"
                "2. **`twice`** (`table.hpp`, functions `twice` and `touch`; `ctest "
                "--output-on-failure -L ex_twice`;\n   needs `table_size`):\n"
                "   double every value.\n   Second hint line.\n\n## Tests")
        c.expect(want in new, f"README items in the course's order, hints kept:\n{new}")
        c.expect(sync_readme(course, "ch01", "chapters/01_x/README.md", new)[0] == new,
                 "a synced README is a fixed point")
        _, problems = sync_readme(course, "ch01", "p", README.replace("1. `twice`", "1. `thrice`"))
        c.expect(any("no item with hints for exercise 'twice'" in p for p in problems),
                 f"a missing item: {problems}")
    return course


def mutant_files(c, regions):
    mutants, errors = parse_mutants("m.txt", MUTANTS, "table_size")
    c.expect(errors == [] and [m.description for m in mutants] == ["off by one", "the solution"]
             and mutants[0].body == ["    return 1;"], f"mutants parsed: {mutants} {errors}")
    r = regions[0]
    applied = apply_mutant(SOURCE, r, mutants[0])
    c.expect("    // BEGIN EXERCISE table_size\n    return 1;\n    // END EXERCISE" in applied,
             "a mutant replaces the region's body")
    _, errors = parse_mutants("m.txt", "stray\n== \n", "table_size")
    c.expect(any("before the first" in e for e in errors) and any("description" in e
                                                                   for e in errors), f"{errors}")
    return mutants


def instrumented(c, regions):
    """One build, every variant: the instrumented file runs the solution, the stub or a mutant as
    the environment says."""
    compiler = shutil.which("c++") or shutil.which("g++")
    if not compiler:
        return
    mutants = {"twice-1": parse_mutants("m.txt", "== triple\n  return x + x + x;\n", "twice-1")[0]}
    text = instrument_text(SOURCE, regions, mutants)
    c.expect(text.count("ris_exercise_mode(") == 4, "three regions switched, one mode function")
    main = ("#include <cstdio>\nint main() {\n  try {\n    std::printf(\"%d\\n\", ris::chx::twice(2));\n"
            "  } catch (const std::logic_error& e) {\n    std::printf(\"%s\\n\", e.what());\n  }\n}\n")
    with tempfile.TemporaryDirectory() as tmp:
        src, exe = os.path.join(tmp, "instrumented.cpp"), os.path.join(tmp, "instrumented")
        with open(src, "w", encoding="utf-8") as f:
            f.write(text + main)
        done = subprocess.run([compiler, "-std=c++20", "-o", exe, src], capture_output=True,
                              text=True)
        c.expect(done.returncode == 0, f"the instrumented file compiles: {done.stderr}")
        for env, want in (({}, "4"), ({"RIS_EXERCISE_MUTANT": "twice-1:1"}, "6"),
                          ({"RIS_EXERCISE_MUTANT": "twice-2:1"}, "4"),
                          ({"RIS_EXERCISE_STUBS": "table_size,twice-1"},
                           "exercise ch01 twice-1: not done")):
            full = dict(os.environ, RIS_EXERCISE_STUBS="", RIS_EXERCISE_MUTANT="")
            full.update(env)
            got = subprocess.run([exe], capture_output=True, text=True, env=full).stdout.strip()
            c.expect(got == want, f"with {env}: want {want!r}, got {got!r}")


def the_copy(c, regions, course):
    """What the copy holds, and that a student's work is not lost."""
    if not shutil.which("git"):
        return
    with tempfile.TemporaryDirectory() as tmp:
        root, out = os.path.join(tmp, "repo"), os.path.join(tmp, "copy")
        sources = {"README.md": "project: `ctest --test-dir build --output-on-failure`\n",
                   "chapters/01_x/main.cpp": "int main() {}\n",
                   "chapters/01_x/table.hpp": SOURCE, "run.sh": "#!/bin/sh\n",
                   "chapters/01_x/README.md": README, "slides/01_deck.md": DECK,
                   "docs/exercise_order.txt": ORDER,
                   "docs/exercises.md": f"# Student\n{STUDENT_LIST_MARK}\n{INSTRUCTOR_MARK}\nx\n",
                   "tests/exercise_mutants/table_size.txt": MUTANTS,
                   "tests/test_x.cpp": 'TEST_CASE("size", "[exercise][ch01][ex_table_size]")'
                                       '\nTEST_CASE("t", "[exercise][ch01][ex_twice]")\n'}
        write_tree(root, sources)
        os.chmod(os.path.join(root, "run.sh"), 0o755)
        write_tree(root, {"untracked.txt": "not part of the copy\n"})
        subprocess.run(["git", "init", "-q", root], check=True)
        subprocess.run(["git", "-C", root, "add", *sources], check=True)
        files = tracked_files(root)
        s, t = scan_tree(root, files), scan_tests(root, files)
        c.expect(s.errors == [] and coverage_errors(s.regions, t, chapters_in_tree(files)) == [],
                 "the synthetic tree is valid")
        course = read_course(root, s.regions)
        stale, problems = sync_docs(root, files, course)
        c.expect(problems == [] and set(stale) == {"chapters/01_x/README.md", "slides/01_deck.md"},
                 f"stale lists found: {sorted(stale)} {problems}")
        c.expect("<!-- exercises ch01 -->\n1. `table_size` — count the rows: `Table::size` in "
                 "`chapters/01_x/table.hpp`\n2. `twice` — double it: `twice`, `touch` in "
                 "`chapters/01_x/table.hpp` (needs table_size)\n" + DECK_END + "\n\nafter"
                 in stale["slides/01_deck.md"], f"deck block: {stale['slides/01_deck.md']}")
        write_tree(root, stale)
        c.expect(sync_docs(root, files, course) == ({}, []), "synced lists are current")
        table, errors = read_mutants(root, files, s.regions)
        c.expect(any("is the region's solution" in e for e in errors) and
                 any("'twice-1' has 0 mutants" in e for e in errors), f"mutant lint: {errors}")
        c.expect(ctest_command_errors(root, files) == [], "ctest commands show failures")
        write_tree(root, {"chapters/01_x/README.md": "run `ctest -L ch01` | x\n"})
        c.expect(len(ctest_command_errors(root, files)) == 1, "a ctest without output on failure")
        write_tree(root, stale)

        def write(**kw):
            return write_copy(root, out, files, s.regions, course, t, **kw)
        c.expect(write().changed == len(sources) - 1, "first write: all but what stays out")
        readme = read_text(out, "README.md")
        c.expect(readme.startswith("# Student") and "`ctest --output-on-failure -L ex_twice` "
                 "(needs `table_size`)" in readme and INSTRUCTOR_MARK not in readme and
                 "x\n" not in readme, f"student README: {readme}")
        c.expect(read_text(out, "README.project.md") == sources["README.md"], "project README")
        for gone in ("untracked.txt", "docs/exercises.md", "tests/exercise_mutants/table_size.txt"):
            c.expect(not os.path.exists(os.path.join(out, gone)), f"{gone} left out of the copy")
        c.expect(os.stat(os.path.join(out, "run.sh")).st_mode & 0o111, "executable bit kept")
        c.expect("not done" in read_text(out, "chapters/01_x/table.hpp"), "stubs written")
        c.expect(write().changed == 0, "second write changes nothing")
        c.expect(write(stubbed={"twice-1"}).changed == 2, "one region stubbed: its file, and the "
                                                          "README's line numbers")
        c.expect(read_text(out, "chapters/01_x/table.hpp").count("not done") == 1, "only it")
        write()
        c.expect(not copy_edits(out).any(), "a fresh copy has no edits")
        student_work(c, root, out, files, s, t, course)


def student_work(c, root, out, files, s, t, course):
    header = "chapters/01_x/table.hpp"
    text = read_text(out, header)
    solved = text.replace('throw std::logic_error("exercise ch01 twice-1: not done");',
                          "return x + x;  // mine")
    write_tree(out, {header: solved})
    edits = copy_edits(out)
    c.expect([n for n, _ in edits.regions] == ["twice-1"] and edits.files == [],
             f"a solved region is an edit: {edits}")
    import exercises
    with contextlib.redirect_stderr(io.StringIO()) as err, contextlib.redirect_stdout(io.StringIO()):
        try:
            exercises.main(["--root", root, "--out", out])
            refused = False
        except SystemExit as e:
            refused = e.code not in (0, None)
    c.expect(refused and "region twice-1 (chapters/01_x/table.hpp)" in err.getvalue(),
             f"./ris exercises refuses to overwrite it and lists it: {err.getvalue()}")
    c.expect(read_text(out, header) == solved, "and writes nothing")
    # The tree moves on: a new task line in the stub, a new test; the student's region stays.
    write_tree(root, {"chapters/01_x/table.hpp": SOURCE.replace(
        "  // BEGIN EXERCISE twice-2\n", "  // BEGIN EXERCISE twice-2\n  // Double it.\n"),
        "tests/test_x.cpp": read_text(root, "tests/test_x.cpp") + "// new\n"})
    s2 = scan_tree(root, files)
    w = write_copy(root, out, files, s2.regions, course, t, edits=copy_edits(out))
    now = read_text(out, header)
    c.expect("return x + x;  // mine" in now and "  // Double it.\n" in now and
             now.count("not done") == 2 and read_text(out, "tests/test_x.cpp").endswith("// new\n")
             and w.notes == [], f"--update keeps the region, brings the rest:\n{now}\n{w.notes}")
    c.expect([n for n, _ in copy_edits(out).regions] == ["twice-1"],
             "after the update the region is still the student's")
    # An edit outside the regions: kept while the tree leaves the file alone, else FILE.new.
    write_tree(out, {header: now + "// my helper\n"})
    c.expect(copy_edits(out).files == [header], "an edit outside the regions")
    write_copy(root, out, files, s2.regions, course, t, edits=copy_edits(out))
    c.expect(read_text(out, header).endswith("// my helper\n"), "kept when the tree is the same")
    write_tree(root, {"chapters/01_x/table.hpp": SOURCE})
    w = write_copy(root, out, files, scan_tree(root, files).regions, course, t,
                   edits=copy_edits(out))
    c.expect(read_text(out, header).endswith("// my helper\n") and
             os.path.isfile(os.path.join(out, header + ".new")) and len(w.notes) == 1,
             f"changed in the tree too: kept, the new version beside it: {w.notes}")
    w = write_copy(root, out, files, scan_tree(root, files).regions, course, t)
    c.expect(read_text(out, header).count("not done") == 3 and not copy_edits(out).any(),
             "--force writes over everything")
    c.expect(os.path.isfile(os.path.join(out, STATE_FILE)), "the copy records what it wrote")


LEAK_REGION = """\
inline float estimate(const Sample& s, float* beta) {
  // BEGIN EXERCISE estimate
  // Task: the weighted value.
  const float value = s.f * s.cos_theta / s.pdf_sa;
  *beta *= s.weight;
  return value;
  // END EXERCISE
}
"""


def leaks(c):
    """A region's solution lines found outside it in the copy: two of them together, or one long
    line; one short formula alone, idioms and the region itself are not a leak; the list of the
    repeats that stay silences one and goes stale when it matches nothing; a paraphrase of a
    camera region is a leak too."""
    def errors_of(sources):
        with tempfile.TemporaryDirectory() as root:
            write_tree(root, dict(sources, **{"chapters/01_x/est.hpp": LEAK_REGION}))
            files = sorted(sources) + ["chapters/01_x/est.hpp"]
            return leak_errors(root, files, scan_tree(root, files).regions)
    c.expect(errors_of({}) == [], "the region alone: no leak")
    copy = ("void g(const Sample& q, float* beta_) {\n  const float value = q.f;\n"
            "  const float value = s.f * s.cos_theta /\n      s.pdf_sa;  // wrapped\n"
            "  *beta_ *= s.weight;  // a member's '_'\n}\n")
    found = errors_of({"common/g.cpp": copy})
    c.expect(len(found) == 1 and "common/g.cpp:3" in found[0] and "region estimate" in found[0],
             f"two solution lines together, wrapped and renamed: one leak: {found}")
    c.expect(errors_of({"tests/test_g.cpp": copy}) == [], "the tests' oracles are not searched")
    c.expect(errors_of({"common/h.cpp": "  *beta *= s.weight;\n  const float u = "
                        "s.get_1d(SampleUse::Light);\n  for (int k = 0; k < n; ++k) {\n"}) == [],
             "one short formula beside idioms: no leak")
    c.expect(len(errors_of({"common/h.cpp": "  return 1;\n  *beta *= s.weight;\n  x();\n  y();\n"
                            "  z();\n  w();\n  v();\n  const float value = s.f * s.cos_theta / "
                            "s.pdf_sa;\n"})) == 0, "two solution lines farther apart than the window")
    known = f"# repeats\ncommon/g.cpp | estimate | it stays | for a reason\n"
    c.expect(errors_of({"common/g.cpp": copy, REPEATS_FILE: known}) == [], "a listed repeat")
    stale = errors_of({REPEATS_FILE: known})
    c.expect(len(stale) == 1 and "no longer repeated" in stale[0], f"a stale entry: {stale}")
    bad = errors_of({REPEATS_FILE: "common/g.cpp | estimate\n"})
    c.expect(len(bad) == 1 and "want 'path | region | why'" in bad[0], f"a malformed line: {bad}")
    # A paraphrase (exercise_leaks.PARAPHRASES): the shutter's time drawn in other words.
    shutter = ("float shutter_time(Sampler& sampler) {\n  float t = 0;\n"
               "  // BEGIN EXERCISE ch06/shutter_time\n  t = sampler.get_1d(SampleUse::Time);\n"
               "  // END EXERCISE\n  return t;\n}\n")
    c.expect(errors_of({"common/t.cpp": shutter}) == [], "the shutter region alone: no leak")
    again = errors_of({"common/t.cpp": shutter,
                       "common/u.cpp": "  c.time = s.get_1d(SampleUse::Time);  // the same\n"})
    c.expect(len(again) == 1 and "common/u.cpp:1" in again[0] and "region shutter_time" in again[0],
             f"the shutter's time drawn in other words outside its region: one leak: {again}")


def self_test():
    c = Checks()
    regions = regions_and_stub(c)
    regions_to_tests(c, regions)
    course = course_and_lists(c, regions)
    mutant_files(c, regions)
    instrumented(c, regions)
    the_copy(c, regions, course)
    leaks(c)
    print(f"exercises self-test: all {c.count} checks passed")
    return 0
