"""exercise_copy: the student copy, written without losing a student's work.

The copy is every file git tracks, with each region's body replaced by its leading comment lines
and the stub, `#include <stdexcept>` added where a stubbed file lacks it, README.md replaced by
the student README and the project's README kept as README.project.md. The instructor's material
stays out: docs/exercises.md (its student part is the README) and tests/exercise_mutants/ (wrong
solutions, each one mistake away from the right one).

The copy remembers what it was written with (.exercises-state.json: each file's SHA-256 and each
region's body as written), so a later run can tell a student's edits from its own output:
  - a region whose body differs from what was written is edited (a solved or started exercise);
  - a file that differs elsewhere is edited outside its regions (a helper, a note).
Writing over edits is refused unless `force`; `update` writes the new files and keeps the edits:
an edited region keeps the student's body in the new file, a file edited outside its regions is
kept as it is when the tree did not change it, and otherwise left alone with the new version
beside it as FILE.new. Files are rewritten only when their bytes change, so a rebuild of the copy
is incremental.
"""

import hashlib
import json
import os
import re
from dataclasses import dataclass, field

from exercise_course import student_readme
from exercise_mutants import MUTANT_DIR, REPEATS_FILE
from exercise_regions import BEGIN_RE, STDEXCEPT_RE, read_text, scan_source

STATE_FILE = ".exercises-state.json"
OLD_MANIFEST = ".exercises-manifest"
LEFT_OUT = ("docs/exercises.md", MUTANT_DIR + "/", REPEATS_FILE)


def digest(data):
    return hashlib.sha256(data).hexdigest()


# ---------------------------------------------------------------- the stripper

def strip_text(text, regions):
    """The student's version of one file: every region in `regions` replaced by its leading
    comment lines and the stub, and <stdexcept> included."""
    lines = text.split("\n")
    out, k = [], 0
    for r in sorted(regions, key=lambda r: r.begin):
        out += lines[k:r.begin + 1]
        j = r.begin + 1
        while j < r.end and lines[j].strip().startswith("//"):
            out.append(lines[j])
            j += 1
        out.append(r.stub())
        k = r.end
    out += lines[k:]
    if regions and not STDEXCEPT_RE.search(text):
        out = insert_include(out)
    return "\n".join(out)


# The instrumented copy (--check-each, --check-alone, --check-mutants): every region keeps its
# solution and gets its stub and its mutants too, chosen when the program runs, so that one build
# serves every variant. RIS_EXERCISE_STUBS lists the regions that act as stubs (comma-separated),
# RIS_EXERCISE_MUTANT names one region and the number of the mutant it runs ("region:2").
MODE_FUNCTION = """\
#ifndef RIS_EXERCISE_MODE_DEFINED  // written by tools/exercises.py into its instrumented copy
#define RIS_EXERCISE_MODE_DEFINED
#include <cstdlib>
#include <stdexcept>
#include <string>
// -1: the region acts as its stub; k > 0: it runs its mutant k; 0: its solution.
inline int ris_exercise_mode(const char* region) {
  const std::string name(region);
  const char* stubs = std::getenv("RIS_EXERCISE_STUBS");
  if (stubs && ("," + std::string(stubs) + ",").find("," + name + ",") != std::string::npos)
    return -1;
  const char* mutant = std::getenv("RIS_EXERCISE_MUTANT");
  const std::string m = mutant ? mutant : "";
  return m.rfind(name + ":", 0) == 0 ? std::atoi(m.c_str() + name.size() + 1) : 0;
}
#endif"""


def instrumented_body(region, solution, mutants):
    """The lines of a region's body in the instrumented copy."""
    ind, mode = region.indent, "ris_exercise_mode_" + region.name.replace("-", "_")
    out = [f'{ind}static const int {mode} = ris_exercise_mode("{region.name}");',
           f"{ind}if ({mode} < 0) {region.stub().strip()}"]
    for m in mutants:
        out.append(f"{ind}{'else ' if len(out) > 2 else ''}if ({mode} == {m.number}) {{")
        out += m.body
        out.append(f"{ind}}}")
    if len(out) > 2:
        out.append(f"{ind}else {{")
        out += solution
        out.append(f"{ind}}}")
    else:
        out += solution
    return out


def instrument_text(text, regions, mutants):
    """The instrumented version of one file (see MODE_FUNCTION); mutants: {region: [Mutant]}."""
    lines = text.split("\n")
    out, k = [], 0
    for r in sorted(regions, key=lambda r: r.begin):
        out += lines[k:r.begin + 1]
        out += instrumented_body(r, lines[r.begin + 1:r.end], mutants.get(r.name, []))
        k = r.end
    out += lines[k:]
    first = min(r.begin for r in regions)
    includes = [j for j in range(first) if re.match(r"^[ \t]*#[ \t]*include\b", out[j])]
    at = includes[-1] + 1 if includes else next(
        (j + 1 for j in range(first) if re.match(r"^[ \t]*#[ \t]*pragma[ \t]+once\b", out[j])), 0)
    return "\n".join(out[:at] + MODE_FUNCTION.split("\n") + out[at:])


def insert_include(lines):
    include = "#include <stdexcept>  // the exercise stubs throw std::logic_error"
    for k, line in enumerate(lines):
        if re.match(r"^[ \t]*#[ \t]*include\b", line):
            return lines[:k] + [include] + lines[k:]
    for k, line in enumerate(lines):
        if re.match(r"^[ \t]*#[ \t]*pragma[ \t]+once\b", line):
            return lines[:k + 1] + [include] + lines[k + 1:]
    return [include] + lines


def region_bodies(path, text):
    """{region name: body lines} of a file's text, None when its markers do not parse."""
    scan = scan_source(path, text)
    if scan.errors:
        return None
    lines = text.split("\n")
    return {r.name: lines[r.begin + 1:r.end] for r in scan.regions}


def with_bodies(path, text, bodies):
    """The text with the bodies of the named regions replaced."""
    scan = scan_source(path, text)
    lines, out, k = text.split("\n"), [], 0
    for r in sorted(scan.regions, key=lambda r: r.begin):
        if r.name in bodies:
            out += lines[k:r.begin + 1] + bodies[r.name]
            k = r.end
    return "\n".join(out + lines[k:])


# ---------------------------------------------------------------- what the copy holds

def planned_copy(root, files, regions, course, tests, stubbed=None, mutants=None):
    """{path in the copy: (bytes, mode)}. stubbed: names of the regions to stub (default all);
    mutants: {region name: [Mutant]} for the instrumented copy (every region instrumented)."""
    by_file = {}
    for r in regions:
        if mutants is not None or stubbed is None or r.name in stubbed:
            by_file.setdefault(r.path, []).append(r)
    plan, lines = {}, {}
    has_template = os.path.isfile(os.path.join(root, "docs/exercises.md"))
    for path in files:
        src = os.path.join(root, path)
        if os.path.islink(src) or not os.path.isfile(src) or path.startswith(LEFT_OUT):
            continue
        mode = os.stat(src).st_mode & 0o777
        rel = "README.project.md" if path == "README.md" and has_template else path
        if path in by_file and mutants is not None:
            plan[rel] = (instrument_text(read_text(root, path), by_file[path], mutants)
                         .encode("utf-8"), mode)
        elif path in by_file:
            text = strip_text(read_text(root, path), by_file[path])
            for k, line in enumerate(text.split("\n"), 1):
                m = BEGIN_RE.match(line)
                if m:
                    lines[m.group(3)] = k
            plan[rel] = (text.encode("utf-8"), mode)
        else:
            with open(src, "rb") as f:
                plan[rel] = (f.read(), mode)
    if has_template:
        plan["README.md"] = (student_readme(root, course, tests, lines).encode("utf-8"), 0o644)
    return plan


# ---------------------------------------------------------------- a student's edits

@dataclass
class Edits:
    regions: list = field(default_factory=list)  # (region name, path)
    files: list = field(default_factory=list)  # edited outside their regions
    bodies: dict = field(default_factory=dict)  # path -> {region name: the student's body}
    state: dict = None  # what the copy was written with; None: not a copy of this tool

    def any(self):
        return bool(self.regions or self.files)

    def describe(self):
        out = [f"  region {name} ({path})" for name, path in self.regions]
        return out + [f"  {path} (edited outside its regions)" for path in self.files]


def load_state(out):
    path = os.path.join(out, STATE_FILE)
    if not os.path.isfile(path):
        return None
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def copy_edits(out):
    """What was edited in the copy at out since it was written."""
    edits = Edits(state=load_state(out))
    if edits.state is None:
        return edits
    written = edits.state.get("regions", {})
    for rel, recorded in sorted(edits.state.get("files", {}).items()):
        path = os.path.join(out, rel)
        if not os.path.isfile(path):
            continue
        with open(path, "rb") as f:
            data = f.read()
        if digest(data) == recorded:
            continue
        mine = {n: b for n, b in written.items() if b["path"] == rel}
        try:
            text = data.decode("utf-8")
            bodies = region_bodies(rel, text) if mine else {}
        except UnicodeDecodeError:
            bodies = None
        if bodies is None:
            edits.files.append(rel)
            continue
        changed = {n: bodies[n] for n in mine if n in bodies and bodies[n] != mine[n]["body"]}
        edits.regions += [(n, rel) for n in sorted(changed)]
        edits.bodies[rel] = changed
        restored = with_bodies(rel, text, {n: mine[n]["body"] for n in changed})
        if digest(restored.encode("utf-8")) != recorded or set(mine) - set(bodies):
            edits.files.append(rel)
    return edits


# ---------------------------------------------------------------- writing

class CopyWriter:
    """Writes the planned files into the copy (only those whose bytes change: mtimes stay, builds
    stay incremental), records the state, and removes what an earlier run wrote that is no longer
    part of the copy. With `edits` (an update) a student's edits are carried over or kept."""

    def __init__(self, out, region_paths, edits=None):
        self.out, self.region_paths, self.edits = out, region_paths, edits
        self.files, self.regions, self.changed, self.notes = {}, {}, 0, []

    def _put(self, rel, data, mode):
        dest = os.path.join(self.out, rel)
        if os.path.isfile(dest) and not os.path.islink(dest):
            with open(dest, "rb") as f:
                if f.read() == data:
                    os.chmod(dest, mode)
                    return
        os.makedirs(os.path.dirname(dest) or ".", exist_ok=True)
        tmp = dest + ".tmp-exercises"
        with open(tmp, "wb") as f:
            f.write(data)
        os.chmod(tmp, mode)
        os.replace(tmp, dest)
        self.changed += 1

    def write(self, rel, data, mode=0o644):
        self.files[rel] = digest(data)
        text = None
        if rel in self.region_paths:
            text = data.decode("utf-8")
            for name, body in (region_bodies(rel, text) or {}).items():
                self.regions[name] = {"path": rel, "body": body}
        e = self.edits
        if e is not None and rel in e.files:
            old = e.state.get("files", {}).get(rel)
            if old != self.files[rel]:
                self._put(rel + ".new", data, mode)
                self.notes.append(f"{rel}: edited outside its regions and changed in the tree: "
                                  f"kept as it is, the new version is {rel}.new")
            return
        if e is not None and e.bodies.get(rel) and text is not None:
            present = region_bodies(rel, text) or {}
            keep = {n: b for n, b in e.bodies[rel].items() if n in present}
            for n in sorted(set(e.bodies[rel]) - set(keep)):
                self.notes.append(f"{rel}: region {n} is gone from the tree; the student's "
                                  f"version of the file is {rel}.mine")
                with open(os.path.join(self.out, rel), "rb") as f:
                    self._put(rel + ".mine", f.read(), mode)
            data = with_bodies(rel, text, keep).encode("utf-8")
        self._put(rel, data, mode)

    def finish(self):
        state = load_state(self.out) or {}
        old = set(state.get("files", {}))
        manifest = os.path.join(self.out, OLD_MANIFEST)
        if os.path.isfile(manifest):
            with open(manifest, encoding="utf-8") as f:
                old |= {rel for rel in f.read().split("\n") if rel}
            os.remove(manifest)
        kept = set(self.edits.files) | {p for _, p in self.edits.regions} if self.edits else set()
        for rel in sorted(old - set(self.files)):
            path = os.path.join(self.out, rel)
            if rel in kept:
                self.notes.append(f"{rel}: no longer part of the copy, kept (it was edited)")
            elif os.path.isfile(path):
                os.remove(path)
        with open(os.path.join(self.out, STATE_FILE), "w", encoding="utf-8") as f:
            json.dump({"files": self.files, "regions": self.regions}, f, indent=0, sort_keys=True)


def write_copy(root, out, files, regions, course, tests, stubbed=None, mutants=None, edits=None):
    """Write the copy into out (see planned_copy): the student copy, one with only the regions in
    `stubbed` stubbed, or with mutants the instrumented copy; edits: the student's, to keep (an
    update).
    Returns the writer (its `changed` count and `notes`)."""
    writer = CopyWriter(out, {r.path for r in regions}, edits)
    for rel, (data, mode) in sorted(planned_copy(root, files, regions, course, tests, stubbed,
                                                 mutants).items()):
        writer.write(rel, data, mode)
    writer.finish()
    return writer
