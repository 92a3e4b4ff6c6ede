"""exercise_leaks: no solution outside its region, in the student copy.

The copy stubs the regions only, so a solution written a second time elsewhere (another
chapter's loop, a shared helper) would stand in plain view beside the stub. Code that does what a
region does calls the region's function instead (DESIGN.md § Exercises). This check reads the
copy as the student gets it (every region stubbed) and looks in its C++ sources for the
solution's own lines.

A region's solution lines are its statements (the code cut after each ';', '{' and '}', so that
wrapping does not matter), each without comments and blanks and with a member's trailing '_'
dropped (lights_ reads as lights). Idioms say nothing about a solution and are not looked for:
statements shorter than MIN_CHARS (`return false;`, `sum += f;`, a brace), drawing random
numbers, loop heads, case labels. A leak is either one solution statement of at least LONG_CHARS
found anywhere outside the region, or WINDOW_HITS distinct ones within WINDOW consecutive
statements of one file: one short formula alone can be a common idiom, two of them together are
the solution.

Searched: the C++ sources of chapters/, common/ and bench/. The tests are not: their oracles are
independent computations of what a region computes, by design, and a student may read them.

A repeat in other words escapes that search. For the regions whose computation is one short
formula that other code is tempted to write again (the camera's), PARAPHRASES gives that formula
as a pattern over the same normalised statements: a statement of the copy outside the region that
matches it is a leak too (the region's function is the only place its computation happens).

A repeat that stays is listed in KNOWN (tests/exercise_repeats.txt), `path | region | why`, so
that the check still fails on any other; an entry that no longer matches fails too.
"""

import re

from exercise_copy import strip_text
from exercise_mutants import REPEATS_FILE
from exercise_regions import SOURCE_EXTENSIONS, read_text

SEARCHED_DIRS = ("chapters/", "common/", "bench/")
KNOWN = REPEATS_FILE
MIN_CHARS = 14
LONG_CHARS = 60
WINDOW = 6
WINDOW_HITS = 2
BLANKS_RE = re.compile(r"\s+")
MEMBER_RE = re.compile(r"\b([A-Za-z][A-Za-z0-9_]*?)_\b")
IDIOM_RE = re.compile(r"\.(get_1d|get_2d|next_double|next_float)\(|^for\(")
LABEL_RE = re.compile(r"^(case[^:]*(::[A-Za-z_][A-Za-z0-9_]*)*:|default:)+")
# region: (pattern over a normalised statement, what it computes)
PARAPHRASES = {
    "camera_ray-1": (re.compile(r"\*([A-Za-z_][A-Za-z0-9_]*\.)?right\+.*\*([A-Za-z_][A-Za-z0-9_]*\.)?up\b"),
                     "the film offset u R + v U"),
    "camera_ray-2": (re.compile(r"normalize\(([A-Za-z_][A-Za-z0-9_]*\.)?direction\+"),
                     "the pinhole direction D + F, normalised"),
    "thin_lens_ray": (re.compile(r"focal_distance/glm::dot\("),
                      "the pinhole ray's point on the plane of focus"),
    "shutter_time": (re.compile(r"get_1d\(SampleUse::Time\)"), "the shutter's uniform time"),
}


def code_of(line):
    """The line without its // comment and without blanks ('' for comment-only lines), a
    member's trailing '_' dropped. Good enough for solution lines: a '//' inside a string literal
    cuts the line short, which only makes it shorter, never a false match."""
    k = line.find("//")
    return MEMBER_RE.sub(r"\1", BLANKS_RE.sub("", line if k < 0 else line[:k]))


def statements(lines, first=1):
    """[(line number, statement)]: the code of the lines cut after every ';', '{' and '}', so
    that a statement wrapped over lines reads the same as on one line; case labels dropped."""
    out, buf, start = [], "", None
    for k, line in enumerate(lines, first):
        for ch in code_of(line):
            if not buf:
                start = k
            buf += ch
            if ch in ";{}":
                out.append((start, LABEL_RE.sub("", buf)))
                buf = ""
    if buf:
        out.append((start, LABEL_RE.sub("", buf)))
    return [(k, t) for k, t in out if t]


def solution_lines(text, region):
    """The region's solution statements, normalised, those long enough to be looked for."""
    lines = text.split("\n")[region.begin + 1:region.end]
    return {t for _, t in statements(lines) if len(t) >= MIN_CHARS and not IDIOM_RE.search(t)}


def leaks_in(path, text, region, wanted):
    """(line number, solution statement) of every leak of `region` in one file of the copy."""
    code = statements(text.split("\n"))
    if region.name in PARAPHRASES:
        pattern = PARAPHRASES[region.name][0]
        found = [(k, c) for k, c in code if pattern.search(c)]
        if found:
            return found
    found = []
    for i, (k, c) in enumerate(code):
        if c not in wanted:
            continue
        near = {d for _, d in code[max(0, i - WINDOW + 1):i + WINDOW] if d in wanted}
        if len(c) >= LONG_CHARS or len(near) >= WINDOW_HITS:
            found.append((k, c))
    return found


def read_known(root, files):
    """{(path, region): line number in KNOWN} and the file's format errors."""
    known, errors = {}, []
    if KNOWN not in files:
        return known, errors
    for k, line in enumerate(read_text(root, KNOWN).split("\n"), 1):
        if not line.strip() or line.startswith("#"):
            continue
        cols = [c.strip() for c in line.split("|", 2)]
        if len(cols) != 3 or not all(cols):
            errors.append(f"{KNOWN}:{k}: want 'path | region | why' (the why may hold '|'), got: {line}")
        else:
            known[(cols[0], cols[1])] = k
    return known, errors


def leak_errors(root, files, regions):
    """One error per file and region in which the student copy shows the region's solution
    (unless KNOWN lists it), and one per entry of KNOWN that matches no such leak."""
    known, errors = read_known(root, files)
    seen = set()
    by_file = {}
    for r in regions:
        by_file.setdefault(r.path, []).append(r)
    wanted = {}
    for path, rs in by_file.items():
        text = read_text(root, path)
        for r in rs:
            wanted[r.name] = (r, solution_lines(text, r))
    for path in files:
        if not path.startswith(SEARCHED_DIRS) or not path.endswith(SOURCE_EXTENSIONS):
            continue
        try:
            text = read_text(root, path)
        except (OSError, UnicodeDecodeError):
            continue
        student = strip_text(text, by_file[path]) if path in by_file else text
        for name, (r, lines) in sorted(wanted.items()):
            hits = leaks_in(path, student, r, lines) if lines or name in PARAPHRASES else []
            if hits and (path, name) in known:
                seen.add((path, name))
            elif hits:
                k, c = hits[0]
                errors.append(f"{path}:{k}: the solution of region {name} ({r.where()}) is in "
                              f"plain view in the student copy ({len(hits)} of its lines here, "
                              f"first: {c}): call the region's function, or make this a region")
    errors += [f"{KNOWN}:{k}: {name} is no longer repeated in {path}: remove the line"
               for (path, name), k in sorted(known.items(), key=lambda e: e[1])
               if (path, name) not in seen]
    return errors
