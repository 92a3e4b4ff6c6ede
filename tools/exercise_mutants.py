"""exercise_mutants: plausible wrong solutions of every region, kept beside the tests.

tests/exercise_mutants/<region>.txt holds the wrong solutions of one region: comment lines ('#')
first, then one block per mutant,

    == what the mistake is, in one line
    <the region's body as the mistaken student would write it>

Each body replaces everything between the region's BEGIN and END lines. `--check-mutants` builds
the reference copy with one mutant at a time and requires the region's own `ex_` label to fail:
the exercise's tests catch that mistake. The directory is left out of the student copy (a mutant
is a solution with one mistake in it).
"""

import os
from dataclasses import dataclass

from exercise_regions import read_text

MUTANT_DIR = "tests/exercise_mutants"
# The repeats of a solution outside its region that stay, with their reasons (exercise_leaks.py):
# instructor material like the mutants, left out of the copy.
REPEATS_FILE = "tests/exercise_repeats.txt"
MIN_MUTANTS = 2


@dataclass
class Mutant:
    region: str
    number: int  # 1-based, in its file
    description: str
    body: list  # lines
    where: str  # file:line of its '==' line

    def label(self):
        return f"{self.region}#{self.number}"


def parse_mutants(path, text, region):
    """The mutants of one file and what is wrong with it."""
    mutants, errors, current = [], [], None
    for k, line in enumerate(text.split("\n"), 1):
        if line.startswith("== "):
            current = Mutant(region, len(mutants) + 1, line[3:].strip(), [], f"{path}:{k}")
            mutants.append(current)
        elif current is not None:
            current.body.append(line)
        elif line.strip() and not line.startswith("#"):
            errors.append(f"{path}:{k}: text before the first '== description' line")
    for m in mutants:
        while m.body and not m.body[-1].strip():
            m.body.pop()
        if not m.description:
            errors.append(f"{m.where}: a mutant needs a one-line description of its mistake")
        if not any(line.strip() for line in m.body):
            errors.append(f"{m.where}: mutant '{m.description}' has no body")
    return mutants, errors


def region_body(text, region):
    """The lines strictly between a region's markers in the file's text."""
    return text.split("\n")[region.begin + 1:region.end]


def apply_mutant(text, region, mutant):
    """The file's text with the region's body replaced by the mutant's."""
    lines = text.split("\n")
    return "\n".join(lines[:region.begin + 1] + mutant.body + lines[region.end:])


def normalised(lines):
    return [" ".join(line.split()) for line in lines if line.strip()]


def read_mutants(root, files, regions):
    """{region name: [Mutant]} and the errors: a file for a region that does not exist, fewer than
    MIN_MUTANTS mutants, a mutant that is the solution itself."""
    by_name = {r.name: r for r in regions}
    table, errors = {r.name: [] for r in regions}, []
    for path in files:
        if not (path.startswith(MUTANT_DIR + "/") and path.endswith(".txt")):
            continue
        name = os.path.basename(path)[:-len(".txt")]
        if name not in by_name:
            errors.append(f"{path}: no region is named '{name}' (one file per region: "
                          f"{MUTANT_DIR}/<region>.txt)")
            continue
        mutants, e = parse_mutants(path, read_text(root, path), name)
        errors += e
        solution = normalised(region_body(read_text(root, by_name[name].path), by_name[name]))
        for m in mutants:
            if normalised(m.body) == solution:
                errors.append(f"{m.where}: mutant '{m.description}' is the region's solution")
        table[name] = mutants
    for r in regions:
        if len(table[r.name]) < MIN_MUTANTS:
            errors.append(f"{r.where()}: region '{r.name}' has {len(table[r.name])} mutants in "
                          f"{MUTANT_DIR}/{r.name}.txt; it needs at least {MIN_MUTANTS} plausible "
                          f"wrong solutions that its tests catch")
    return table, errors
