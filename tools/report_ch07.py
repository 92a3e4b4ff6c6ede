"""report_ch07: chapter 07's section, the lecture's MIS experiments (the lecture's slides 7-9: the orthogonal surfaces and Veach's plates; Veach 1997, ch. 9).

The runs are those of tools/showcase_chapters/ch07_mis.py. Every run but the references wrote its
stats and a per-pixel CSV (--stderr-csv: px,py,distance,mean,std_dev,std_error,emitter,glossy,x);
the references wrote the same CSV, whose std_error is their own noise. The section shows, each with
its images, tables and a CSV written beside them (out/report/ch07_mis/experimentN.csv):
  1. Veach's plates with the lights chosen by power and uniformly: errors per light strip at equal
     samples (light 2, BSDF 2, MIS 1 + 1) and efficiencies at equal time, mean +- sd over the seeds,
     beside the reference's own estimated error;
  2. the orthogonal plates: (a) light sampling at 3 spp, (b) BSDF sampling, (c) power MIS, and (d) the
     per-pixel standard deviation over the average distance to the light, binned, plotted;
  3. the heuristics side by side on both scenes at equal samples.
Errors are over the pixel means of the CSVs (channel averages): MSE = mean (m - r)^2, relMSE = mean
(m - r)^2 / (r^2 + 0.01) (common/image/metrics.hpp's epsilon); the reference's own MSE is the mean of its
std_error^2, its relMSE the same over r^2 + 0.01. An error whose reference error is more than a
quarter of it (in RMSE) is flagged.
"""

import csv
import math
import os
import re

import report
from report import esc, fmt, image, table

HEURISTICS = ["balance", "power_b2", "power_b3", "cutoff_a0.1", "cutoff_a0.3", "maximum"]
SELECTIONS = [("p", "power"), ("u", "uniform")]
TECHNIQUES = ["light", "bsdf", "balance", "power"]
TECHNIQUE_NAMES = {"light": "light (2)", "bsdf": "BSDF (2)", "balance": "MIS balance (1 + 1)",
                   "power": "MIS power (1 + 1)"}
# Veach's plates: the light over each strip of x (the lights at x = -3.75, -1.25, 1.25, 3.75).
STRIP_EDGES = (-2.5, 0.0, 2.5)
STRIP_NAMES = ["light 1 (r 0.033)", "light 2 (r 0.1)", "light 3 (r 0.3)", "light 4 (r 0.9)"]
REL_MSE_EPSILON = 1e-2  # common/image/metrics.hpp kRelMseEpsilon
FLAG_RATIO = 0.25       # an error is flagged where the reference's own RMSE exceeds this share of it


_PIXELS = {}


def read_pixels(path):
    """The rows of a --stderr-csv file as dicts of floats; [] when it cannot be read. Each file is
    read once per report (the tables measure the same runs against several pixel sets)."""
    if path not in _PIXELS:
        try:
            with open(path, encoding="utf-8") as f:
                lines = csv.reader(f)
                header = next(lines)
                _PIXELS[path] = [dict(zip(header, map(float, row))) for row in lines]
        except (OSError, ValueError, TypeError, StopIteration):
            _PIXELS[path] = []
    return _PIXELS[path]


def pixel_csv(run, chapter_dir):
    return os.path.join(chapter_dir, run.name + ".csv")


def pixel_variances(rows):
    """The per-sample variance of every pixel (the film's Welford statistics): the estimator's own
    noise, free of the reference's."""
    return sorted(r["std_dev"] ** 2 for r in rows)


def mean_variance(rows):
    v = pixel_variances(rows)
    return sum(v) / len(v) if v else None


def median_variance(rows):
    """The median over pixels: robust against the few pixels where a sub-pixel light or highlight
    makes the pixel's estimate itself rare-event noise, which no direct-light strategy changes."""
    v = pixel_variances(rows)
    return v[len(v) // 2] if v else None


def strip_of(x):
    """The light strip (0 = the smallest light, on the left) of a point at world x."""
    return sum(1 for edge in STRIP_EDGES if x >= edge)


_IMAGES = {}


def image_means(path):
    """The channel average of a linear PFM as an array of rows top to bottom (the chapters write
    the bottom row first), or None when it cannot be read; each file is read once per report."""
    import numpy as np
    if path not in _IMAGES:
        _IMAGES[path] = None
        try:
            with open(path, "rb") as f:
                if f.readline().strip() == b"PF":
                    w, h = (int(v) for v in f.readline().split())
                    order = "<f4" if float(f.readline()) < 0 else ">f4"
                    data = np.frombuffer(f.read(12 * w * h), dtype=order)
                    if data.size == 3 * w * h:
                        _IMAGES[path] = data.reshape(h, w, 3)[::-1].astype(np.float64).mean(axis=2)
        except (OSError, ValueError):
            pass
    return _IMAGES[path]


def csv_arrays(rows):
    """A --stderr-csv file's columns as arrays over the image (height x width, from the largest px
    and py): "mean", "std_error", "std_dev", "x", and the masks "hit" (the pixel sees a surface),
    "glossy" (a Phong plate) and "emitter" (a light); None for no rows."""
    import numpy as np
    if not rows:
        return None
    w = int(max(r["px"] for r in rows)) + 1
    h = int(max(r["py"] for r in rows)) + 1
    out = {k: np.zeros((h, w)) for k in ("mean", "std_error", "std_dev", "x")}
    for k in ("hit", "glossy", "emitter"):
        out[k] = np.zeros((h, w), dtype=bool)
    for r in rows:
        y, x = int(r["py"]), int(r["px"])
        for k in ("mean", "std_error", "std_dev", "x"):
            out[k][y, x] = r[k]
        out["hit"][y, x] = True
        out["glossy"][y, x] = bool(r.get("glossy"))
        out["emitter"][y, x] = bool(r.get("emitter"))
    return out


def pixel_sets(ref):
    """Named pixel masks from the reference's csv_arrays: "image" (every pixel that sees a surface),
    "plates" (the pixels that see a glossy plate), "strip0".."strip3" (the plates' pixels over each
    light, by the world x of the point seen) and "diffuse" (the floor and the wall, lit by the fill
    light: neither plate nor light)."""
    import numpy as np
    strip = np.zeros(ref["x"].shape, dtype=int)
    for edge in STRIP_EDGES:
        strip += ref["x"] >= edge
    sets = {"image": ref["hit"], "plates": ref["glossy"]}
    for k in range(4):
        sets[f"strip{k}"] = ref["glossy"] & (strip == k)
    sets["diffuse"] = ref["hit"] & ~ref["glossy"] & ~ref["emitter"]
    return sets


def errors(got, ref, mask):
    """(MSE, relMSE) of a run's pixel means `got` (an array) against the reference's csv_arrays over
    the mask; (None, None) without a run, an image of another size or an empty mask."""
    if got is None or ref is None or got.shape != ref["mean"].shape or not mask.any():
        return None, None
    se = (got[mask] - ref["mean"][mask]) ** 2
    return float(se.mean()), float((se / (ref["mean"][mask] ** 2 + REL_MSE_EPSILON)).mean())


def reference_errors(ref, mask):
    """The reference's own estimated (MSE, relMSE) over the mask: its per-pixel variance of the mean."""
    if ref is None or not mask.any():
        return None, None
    var = ref["std_error"][mask] ** 2
    return float(var.mean()), float((var / (ref["mean"][mask] ** 2 + REL_MSE_EPSILON)).mean())


def run_means(run, chapter_dir):
    """A run's pixel means: its PFM when it wrote one, else its CSV's means."""
    pfm = [p for p in run.images if p.endswith(".pfm")]
    if pfm:
        return image_means(pfm[0])
    arrays = csv_arrays(read_pixels(pixel_csv(run, chapter_dir)))
    return arrays["mean"] if arrays else None


def mean_sd(values):
    """(mean, sample standard deviation) of the values that are not None; (None, None) for none,
    sd None for one."""
    v = [x for x in values if x is not None]
    if not v:
        return None, None
    m = sum(v) / len(v)
    return m, (math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else None)


def pm(mean, sd, digits=3):
    """mean +- sd for a table cell."""
    if mean is None:
        return "-"
    return fmt(mean, digits) + (f" &plusmn; {fmt(sd, 2)}" if sd is not None else "")


def flagged(cell, error, reference_error):
    """The cell marked when the reference's own RMSE exceeds FLAG_RATIO of the error's RMSE."""
    if error and reference_error is not None and math.sqrt(reference_error) > FLAG_RATIO * math.sqrt(error):
        return f'<span class="error" title="the reference\'s own error exceeds a quarter of this one">{cell} !</span>'
    return cell


def corrected(error, reference_error):
    """The error with the reference's own noise removed (E[measured MSE] = true MSE + the
    reference's variance, DESIGN.md "The report"); None when the reference's noise covers it."""
    if error is None or reference_error is None:
        return error
    return error - reference_error if error > reference_error else None


def seed_runs(by_name, name):
    """The runs of `name` over its seeds: name, name_seed2, name_seed3, ..."""
    pattern = re.compile(re.escape(name) + r"(_seed\d+)?$")
    return [r for n, r in sorted(by_name.items()) if pattern.match(n)]


def samples_per_pixel(stats):
    """Direct-light samples per pixel: spp x (light + BSDF samples per vertex; one in one-sample MIS)."""
    st = stats.get("strategy", {})
    per = 1 if st.get("one_sample") else st.get("light_samples", 0) + st.get("bsdf_samples", 0)
    return (stats.get("spp") or 0) * per


def veach_name(prefix, selection_key, technique):
    return f"{prefix}_bsdf" if technique == "bsdf" else f"{prefix}_{selection_key}_{technique}"


def veach_measures(by_name, chapter_dir, ref, sets, reference):
    """{(selection, technique): {"mse": {set: (mean, sd)}, "rel": {...}, "eff_mse": (mean, sd),
    "eff_rel": (mean, sd), "samples": n, "seconds": (mean, sd)}} over the seeds of Veach's runs; the
    efficiencies 1 / (error x seconds) on the plates' pixels are those of the equal-time runs, with
    the reference's own error `reference` (MSE, relMSE) on the plates removed."""
    out = {}
    for key, selection in SELECTIONS:
        for technique in TECHNIQUES:
            runs = seed_runs(by_name, veach_name("veach", key, technique))
            timed = seed_runs(by_name, veach_name("veach_time", key, technique))
            if not runs:
                continue
            pixels = [run_means(r, chapter_dir) for r in runs]
            m = {"mse": {}, "rel": {}, "seeds": len(runs),
                 "samples": samples_per_pixel(runs[0].stats or {})}
            for name, mask in sets.items():
                values = [errors(p, ref, mask) for p in pixels]
                m["mse"][name] = mean_sd([v[0] for v in values])
                m["rel"][name] = mean_sd([v[1] for v in values])
            eff_mse, eff_rel, seconds = [], [], []
            for r in timed:
                mse, rel = errors(run_means(r, chapter_dir), ref, sets["plates"])
                mse, rel = corrected(mse, reference[0]), corrected(rel, reference[1])
                t = (r.stats or {}).get("seconds")
                seconds.append(t)
                eff_mse.append(1 / (mse * t) if mse and t else None)
                eff_rel.append(1 / (rel * t) if rel and t else None)
            m["eff_mse"], m["eff_rel"], m["seconds"] = mean_sd(eff_mse), mean_sd(eff_rel), mean_sd(seconds)
            m["time_seeds"] = len(timed)
            out[(selection, technique)] = m
    return out


def strip_table(measured, selection, measure, reference):
    """One selection's table: per strip, on the plates and over the image, the error `measure`
    ("mse" or "rel") of every technique, mean +- sd over the seeds, each MIS row's ratio to the
    better single technique (the reference's own error removed from both), and the reference's own
    error."""
    columns = ["strip0", "strip1", "strip2", "strip3", "plates", "diffuse", "image"]
    rows, classes = [], []
    for technique in TECHNIQUES:
        m = measured.get((selection, technique))
        if not m:
            continue
        cells = [esc(TECHNIQUE_NAMES[technique]), fmt(m["samples"])]
        for c in columns:
            mean, sd = m[measure][c]
            cells.append(flagged(pm(mean, sd), mean, reference[c][0 if measure == "mse" else 1]))
        rows.append(cells)
        classes.append("")
    for technique in ("balance", "power"):
        m = measured.get((selection, technique))
        singles = [measured.get((selection, t)) for t in ("light", "bsdf")]
        if not m or not all(singles):
            continue
        cells = [f"MIS {technique} / better single", "-"]
        for c in columns:
            own = reference[c][0 if measure == "mse" else 1]
            mis = corrected(m[measure][c][0], own)
            best = [corrected(s[measure][c][0], own) for s in singles]
            best = min((b for b in best if b is not None), default=None)
            cells.append(fmt(mis / best, 3) if mis is not None and best else "-")
        rows.append(cells)
        classes.append("best")
    rows.append(["reference (its own, estimated)", "-"] +
                [fmt(reference[c][0 if measure == "mse" else 1], 3) for c in columns])
    classes.append("")
    return table(["technique", "samples / pixel"] + STRIP_NAMES + ["all plates", "floor and wall", "whole image"], rows,
                 classes=classes, text_columns=(0,))


def efficiency_table(measured):
    """Efficiency at equal time on the plates' pixels, mean +- sd over the seeds, both selections."""
    rows = []
    for _, selection in SELECTIONS:
        best_single = {}
        for measure in ("eff_mse", "eff_rel"):
            values = [measured[(selection, t)][measure][0] for t in ("light", "bsdf")
                      if (selection, t) in measured and measured[(selection, t)][measure][0]]
            best_single[measure] = max(values) if values else None
        for technique in TECHNIQUES:
            m = measured.get((selection, technique))
            if not m:
                continue
            ratio = lambda k: fmt(m[k][0] / best_single[k], 3) if m[k][0] and best_single[k] else "-"
            rows.append([esc(selection), esc(TECHNIQUE_NAMES[technique]), pm(*m["seconds"]),
                         pm(*m["eff_mse"]), ratio("eff_mse"), pm(*m["eff_rel"]), ratio("eff_rel"),
                         fmt(m["time_seeds"])])
    return table(["selection", "technique", "seconds", "1 / (MSE s)", "x best single", "1 / (relMSE s)",
                  "x best single", "seeds"], rows, text_columns=(0, 1))


def write_veach_csv(path, measured, sets):
    with open(path, "w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow(["selection", "technique", "measure", "pixels", "mean", "sd"])
        for (selection, technique), m in measured.items():
            for measure in ("mse", "rel"):
                for name in sets:
                    w.writerow([selection, technique, measure, name] + ["" if v is None else v for v in m[measure][name]])
            for measure in ("eff_mse", "eff_rel", "seconds"):
                w.writerow([selection, technique, measure, "plates"] + ["" if v is None else v for v in m[measure]])


def plot_strips(measured, reference, path):
    """relMSE per light strip of every technique, power selection (left) and uniform (right), log
    scale, error bars the sd over the seeds; the reference's own relMSE dashed."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharey=True)
    width = 0.2
    for ax, (_, selection) in zip(axes, SELECTIONS):
        for i, technique in enumerate(TECHNIQUES):
            m = measured.get((selection, technique))
            if not m:
                continue
            xs = [s + (i - 1.5) * width for s in range(4)]
            means = [m["rel"][f"strip{s}"][0] or 0 for s in range(4)]
            sds = [m["rel"][f"strip{s}"][1] or 0 for s in range(4)]
            ax.bar(xs, means, width, yerr=sds, capsize=2, label=TECHNIQUE_NAMES[technique])
        for s in range(4):
            ax.plot([s - 2 * width, s + 2 * width], [reference[f"strip{s}"][1]] * 2, "k--", lw=0.8)
        ax.set_yscale("log")
        ax.set_xticks(range(4))
        ax.set_xticklabels(STRIP_NAMES, fontsize=8)
        ax.set_title("lights chosen by power" if selection == "power" else "lights chosen uniformly")
        ax.grid(True, axis="y", which="both", alpha=0.3)
    axes[0].set_ylabel("relMSE on the plates, equal samples")
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)


COLUMNS = ["run", "strategy", "heuristic", "samples", "seeds", "rmse", "rmse_sd", "relmse", "relmse_sd",
           "variance", "variance_sd", "median_variance", "efficiency", "efficiency_sd"]


def seeded_measures(runs, chapter_dir, ref, mask=None, reference_mse=None):
    """One row for the tables of experiments 2 and 3 from a run's seeds: its RMSE and relMSE against
    the reference's csv_arrays (over the mask, default every pixel that sees a surface), the
    per-sample variance of its pixels (mean and median over pixels, from the seeds that wrote a
    CSV) and its efficiency 1 / (MSE x seconds) with the reference's own MSE removed, each mean and
    sd over the seeds."""
    s = runs[0].stats or {}
    st = s.get("strategy") or {}
    rmse, rel, var, median, eff = [], [], [], [], []
    for r in runs:
        mse, relmse = errors(run_means(r, chapter_dir), ref, ref["hit"] if mask is None else mask) if ref else (None, None)
        rmse.append(math.sqrt(mse) if mse is not None else None)
        rel.append(relmse)
        pixels = read_pixels(pixel_csv(r, chapter_dir))
        var.append(mean_variance(pixels))
        median.append(median_variance(pixels))
        true_mse, seconds = corrected(mse, reference_mse), (r.stats or {}).get("seconds")
        eff.append(1 / (true_mse * seconds) if true_mse and seconds else None)
    row = {"run": runs[0].name, "strategy": st.get("strategy"),
           "heuristic": st.get("heuristic") if st.get("strategy") == "mis" else "-",
           "samples": samples_per_pixel(s), "seeds": len(runs)}
    for key, values in (("rmse", rmse), ("relmse", rel), ("variance", var), ("median_variance", median),
                        ("efficiency", eff)):
        row[key], row[key + "_sd"] = mean_sd(values)
    return row


def measured_table(rows, best_key, reference_mse=None, shown=("rmse", "relmse", "variance", "median_variance")):
    """The table of rows (seeded_measures), mean +- sd over the seeds, the lowest best_key (the
    highest efficiency) highlighted; the RMSE flagged where the reference's own MSE is too large a
    share of it."""
    names = {"rmse": "RMSE", "relmse": "relMSE", "variance": "per-sample variance",
             "median_variance": "median pixel variance", "efficiency": "efficiency 1/(MSE s)"}
    values = [r[best_key] for r in rows if r[best_key] is not None]
    best = (max(values) if best_key == "efficiency" else min(values)) if values else None
    cells = []
    for r in rows:
        c = [esc(r["run"]), esc(r["strategy"]), esc(r["heuristic"]), fmt(r["samples"]), fmt(r["seeds"])]
        for k in shown:
            cell = pm(r[k], r[k + "_sd"])
            if k == "rmse":
                cell = flagged(cell, r["rmse"] ** 2 if r["rmse"] else None, reference_mse)
            c.append(cell)
        cells.append(c)
    classes = ["best" if best is not None and r[best_key] == best else "" for r in rows]
    return table(["run", "strategy", "heuristic", "samples / pixel", "seeds"] + [names[k] for k in shown],
                 cells, classes=classes, text_columns=(0, 1, 2))


def write_csv(path, rows, columns):
    with open(path, "w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow(["" if r.get(c) is None else r.get(c) for c in columns])


def csv_link(path, out_dir):
    return f'<p class="note">data: <a href="{esc(os.path.relpath(path, out_dir))}">{esc(os.path.basename(path))}</a></p>'


def images_row(runs, out_dir, captions=None):
    figs = []
    for run in runs:
        for p in run.images:
            if p.endswith(".png") and os.path.exists(p):
                caption = (captions or {}).get(run.name, run.name)
                figs.append(f'<div style="flex: 1 1 23%;">{image(p, out_dir, caption)}</div>')
    return '<div style="display: flex; flex-wrap: wrap; gap: 0.5em;">' + "".join(figs) + "</div>"


def binned(rows, bins=12):
    """(distance, mean std_dev, mean std_dev / mean) per equal-width distance bin."""
    if not rows:
        return []
    lo, hi = min(r["distance"] for r in rows), max(r["distance"] for r in rows)
    width = (hi - lo) / bins or 1
    acc = [[0, 0.0, 0.0, 0.0] for _ in range(bins)]
    for r in rows:
        a = acc[min(bins - 1, int((r["distance"] - lo) / width))]
        a[0] += 1
        a[1] += r["distance"]
        a[2] += r["std_dev"]
        a[3] += r["std_dev"] / r["mean"] if r["mean"] > 0 else 0
    return [(a[1] / a[0], a[2] / a[0], a[3] / a[0]) for a in acc if a[0]]


def plot_std_over_distance(curves, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for name, pts in curves.items():
        axes[0].semilogy([p[0] for p in pts], [p[1] for p in pts], "o-", ms=3, label=name)
        axes[1].semilogy([p[0] for p in pts], [p[2] for p in pts], "o-", ms=3, label=name)
    axes[0].set_ylabel("standard deviation of one sample")
    axes[1].set_ylabel("relative standard deviation")
    for ax in axes:
        ax.set_xlabel("average distance to the light")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)


VEACH_INTRO = (
    "<p>Four plates, sharp (top) to rough (bottom), under four lights of equal power, small (left) to "
    "large (right), and Mitsuba's fill light (Le 800, radius 0.5, high on the right), which lights the "
    "floor. Light sampling is noisy where a big light shows in a sharp plate, BSDF sampling where a "
    "small light shows in a rough one; MIS should be good everywhere. Every sample goes through the "
    "pixel centre (--film-position center), so the errors are the direct-light estimators' alone. "
    "Errors are per light strip (the plates' pixels over each light, by the x of the point seen), on "
    "all the plates and over the image, against the converged reference (first image), mean &plusmn; sd "
    "over the seeds; a value marked ! is one the reference's own error (last row) could spoil.</p>")

WHY_POWER_FAILS = (
    "<p><b>Why choosing lights by power fails here.</b> The fill light has Phi = 4 pi<sup>2</sup> Le "
    "r<sup>2</sup> = 7896 W, each plate light 39.5 W: chosen by power, the fill light takes 98 % of the "
    "light samples and each plate light 0.5 %. But a plate pixel shows the reflection of one plate "
    "light; the fill light, far up and to the right, only adds its faint diffuse term. Power says how "
    "much light a source sends into the whole scene, not how much of the integrand at this receiver it "
    "holds. The light technique's pdf for the light that matters is then 40 times lower than uniform "
    "selection gives it (0.5 % against 20 %), its variance about 40 times higher, and MIS, which weights "
    "each sample by its technique's pdf, trusts the BSDF exactly where the BSDF misses: in the small "
    "lights' strips MIS inherits BSDF sampling's noise. No heuristic repairs a technique whose pdf is "
    "small where the integrand is large; MIS only combines. Uniform selection still spends 20 % on the "
    "fill light; a selection by each light's contribution at the receiver (a light tree, pbrt-v4's "
    "BVHLightSampler) would do better still.</p>")


def section(chapter, runs, out_dir):
    chapter_dir = os.path.join(out_dir, chapter.id)
    os.makedirs(chapter_dir, exist_ok=True)
    by_name = {r.name: r for r in runs}
    pick = lambda names: [by_name[n] for n in names if n in by_name]
    parts = []

    # 1. Veach's plates, both light selections.
    veach_ref = csv_arrays(read_pixels(os.path.join(chapter_dir, "veach_reference.csv")))
    sets = pixel_sets(veach_ref) if veach_ref else {}
    reference = {name: reference_errors(veach_ref, mask) for name, mask in sets.items()}
    measured = veach_measures(by_name, chapter_dir, veach_ref, sets, reference["plates"]) if veach_ref else {}
    ref_run = by_name.get("veach_reference")
    ref_samples = samples_per_pixel(ref_run.stats or {}) if ref_run else None
    compared = [samples_per_pixel(r.stats or {}) for n, r in by_name.items()
                if n.startswith("veach_") and n != "veach_reference"]
    parts += ["<h3>1. Veach's plates: light, BSDF and MIS sampling (slides 8-9)</h3>", VEACH_INTRO]
    if not veach_ref:
        parts.append('<p class="error">the reference of Veach\'s plates wrote no readable CSV: no errors</p>')
    if ref_samples and compared and veach_ref:
        parts.append(f'<p class="note">reference: {fmt(ref_samples)} direct-light samples per pixel '
                     f'(MIS, uniform selection, solid-angle light sampling), {fmt(ref_samples / max(compared), 3)}x '
                     f'the most of any image compared with it; its own RMSE on the plates '
                     f'{fmt(math.sqrt(reference["plates"][0]), 3) if reference["plates"][0] is not None else "-"}.</p>')
    captions = {veach_name("veach", k, t): f"{TECHNIQUE_NAMES[t]}, lights by {s}" for k, s in SELECTIONS for t in TECHNIQUES}
    captions["veach_bsdf"] = "BSDF (2), chooses no light"
    captions["veach_reference"] = "reference"
    parts.append(images_row(pick(["veach_reference", "veach_bsdf"]), out_dir, captions))
    spp = ((by_name["veach_bsdf"].stats or {}) if "veach_bsdf" in by_name else {}).get("spp")
    for key, selection in SELECTIONS if measured else ():
        parts.append(f"<p>Lights chosen by {selection}, equal samples ({fmt(spp)} pixel samples):</p>")
        parts.append(images_row(pick([veach_name("veach", key, t) for t in TECHNIQUES if t != "bsdf"]), out_dir, captions))
        parts.append(f"<p>relMSE, lights chosen by {selection}:</p>")
        parts.append(strip_table(measured, selection, "rel", reference))
        parts.append(f"<p>MSE, lights chosen by {selection}:</p>")
        parts.append(strip_table(measured, selection, "mse", reference))
    if measured:
        plot = os.path.join(chapter_dir, "veach_strips.png")
        plot_strips(measured, reference, plot)
        parts.append(image(plot, out_dir, "Veach's plates: relMSE per light strip, power selection (left) and "
                                          "uniform (right); dashed: the reference's own"))
    parts += [WHY_POWER_FAILS,
              "<p>The two measures disagree on the plates as a whole: MSE is ruled by the brightest pixels "
              "(the smallest light's highlight, radiance up to about 100, white in the picture), where BSDF "
              "sampling is already good and MIS, with half as many BSDF samples, pays for the split; relMSE "
              "weighs every pixel by its own brightness, as the eye reads the figure. At equal samples MIS "
              "is never more than twice as noisy as the better technique (each of its techniques has half "
              "the samples), and it is far better than both where each fails somewhere.</p>",
              "<p>Efficiency on the plates' pixels at equal time (--time, capped at 32 pixel samples so "
              "the reference keeps 16x the samples), mean &plusmn; sd over the seeds:</p>",
              efficiency_table(measured) if measured else ""]
    path1 = os.path.join(chapter_dir, "experiment1.csv")
    write_veach_csv(path1, measured, sets)
    parts.append(csv_link(path1, out_dir))
    curves = {r.name: (r.stats or {}).get("convergence") for r in pick(
        [veach_name("veach_time", k, t) for k, _ in SELECTIONS for t in TECHNIQUES])}
    curves = {k: v for k, v in curves.items() if v}
    if curves:
        plot = os.path.join(chapter_dir, "veach_rmse_vs_time.png")
        report.plot_convergence(curves, plot)
        parts.append(image(plot, out_dir, "Veach's plates at equal time: RMSE over the image vs seconds, "
                                          "log-log, dashed: 1/sqrt(t)"))

    # 2. The orthogonal plates (slide 7).
    plates_ref = csv_arrays(read_pixels(os.path.join(chapter_dir, "plates_reference.csv")))
    plates_ref_mse = reference_errors(plates_ref, plates_ref["hit"])[0] if plates_ref else None
    abc_names = ["plates_a_light_3spp", "plates_b_bsdf_3spp", "plates_c_mis_power_3spp"]
    d_runs = pick(["plates_d_light", "plates_d_bsdf", "plates_d_mis"])
    curves2 = {r.name[len("plates_d_"):]: binned(read_pixels(pixel_csv(r, chapter_dir))) for r in d_runs}
    curves2 = {k: v for k, v in curves2.items() if v}
    path2 = os.path.join(chapter_dir, "experiment2d.csv")
    with open(path2, "w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow(["strategy", "distance", "std_dev", "relative_std_dev"])
        for name, pts in curves2.items():
            for p in pts:
                w.writerow([name] + [f"{v:.6g}" for v in p])
    abc_rows = [seeded_measures(seed_runs(by_name, n), chapter_dir, plates_ref, None, plates_ref_mse)
                for n in abc_names if seed_runs(by_name, n)]
    d_rows = [seeded_measures(seed_runs(by_name, r.name), chapter_dir, plates_ref, None, plates_ref_mse)
              for r in d_runs]
    parts += ["<h3>2. Two orthogonal surfaces, one a light (slide 7)</h3>",
              "<p>(a) light sampling by area, 3 samples per pixel: near the common edge the light is seen "
              "at grazing angles and the 1/r<sup>2</sup> of the area-to-solid-angle conversion blows up; "
              "(b) BSDF sampling (cosine): far from the light most directions miss it; (c) MIS with the "
              "power heuristic; (d) the standard deviation of one sample over the average distance to "
              "the light, binned over the pixels (32 spp each, seed 1).</p>",
              images_row(pick(["plates_reference"] + abc_names), out_dir),
              measured_table(abc_rows, "efficiency", plates_ref_mse, shown=("rmse", "efficiency")),
              f'<p class="note">reference: 512 spp of MIS (1 + 1), 16x the 32 spp of (d); its own RMSE '
              f'{fmt(math.sqrt(plates_ref_mse), 3) if plates_ref_mse is not None else "-"}; the '
              f'efficiencies use the RMSE with it removed.</p>',
              measured_table(d_rows, "variance", plates_ref_mse)]
    if curves2:
        plot = os.path.join(chapter_dir, "std_over_distance.png")
        plot_std_over_distance(curves2, plot)
        parts.append(image(plot, out_dir, "(d) standard deviation over the average distance to the light"))
        rows = [[fmt(p[0], 3)] + [fmt(curves2[k][i][1], 3) if i < len(curves2[k]) else "-" for k in curves2]
                for i, p in enumerate(next(iter(curves2.values())))]
        parts.append(table(["distance"] + [f"std dev, {k}" for k in curves2], rows))
    parts.append(csv_link(path2, out_dir))

    # 3. The heuristics side by side.
    rows3 = []
    veach_heuristics = {"balance": "veach_u_balance", "power_b2": "veach_u_power"}
    for scene, names, ref, mask, ref_mse in (
            ("veach_mis", [veach_heuristics.get(h, "veach_u_" + h) for h in HEURISTICS], veach_ref,
             sets.get("plates"), reference.get("plates", (None,))[0]),
            ("orthogonal_plates", ["plates_mis_" + h for h in HEURISTICS], plates_ref, None, plates_ref_mse)):
        for name in names:
            if seed_runs(by_name, name):
                rows3.append(dict(seeded_measures(seed_runs(by_name, name), chapter_dir, ref, mask, ref_mse),
                                  scene=scene, reference_mse=ref_mse))
    path3 = os.path.join(chapter_dir, "experiment3.csv")
    write_csv(path3, rows3, ["scene"] + COLUMNS)
    parts += ["<h3>3. The heuristics side by side, equal samples</h3>",
              "<p>Balance, power (beta 2, 3), cutoff (alpha 0.1, 0.3) and maximum, one light and one BSDF "
              "sample per pixel sample, 3 seeds (Veach's plates: lights chosen uniformly, errors on the "
              "plates' pixels; the orthogonal plates: the per-sample variance too, the pixels' own). "
              "Veach (1997, 9.2.5) expects balance and power close together and maximum worst; chapter "
              "00 compares them on a 1D integral with an exact value.</p>"]
    for scene, shown in (("veach_mis", ("rmse", "relmse")),
                         ("orthogonal_plates", ("rmse", "relmse", "variance", "median_variance"))):
        rows = [r for r in rows3 if r["scene"] == scene]
        if rows:
            parts += [f"<p>{esc(scene)}:</p>",
                      measured_table(rows, "relmse" if scene == "veach_mis" else "variance",
                                     rows[0]["reference_mse"], shown)]
    parts.append(csv_link(path3, out_dir))
    return "\n".join(parts)


def summary(chapter, runs):
    """Per scene the most efficient technique over the seeds and its margin over the runner-up,
    paired seed by seed (report.summary_row): on Veach's plates at equal time, lights chosen
    uniformly, by the relative RMSE on the plates' pixels; on the orthogonal plates at 3 spp, by
    the RMSE."""
    by_name = {r.name: r for r in runs}
    rows = []
    ref_run = by_name.get("veach_reference")
    chapter_dir = os.path.dirname(ref_run.images[0]) if ref_run and ref_run.images else None
    ref = csv_arrays(read_pixels(os.path.join(chapter_dir, "veach_reference.csv"))) if chapter_dir else None
    if ref:
        sets = pixel_sets(ref)
        ref_rel = reference_errors(ref, sets["plates"])[1]
        measured = []
        for technique in TECHNIQUES:
            figures, flagged = [], False
            for r in seed_runs(by_name, veach_name("veach_time", "u", technique)):
                rel = errors(run_means(r, chapter_dir), ref, sets["plates"])[1]
                seconds = (r.stats or {}).get("seconds")
                if rel and seconds:
                    figures.append(report.SeedFigures(math.sqrt(rel), seconds))
                    flagged = flagged or math.sqrt(ref_rel) > FLAG_RATIO * math.sqrt(rel)
            measured.append((TECHNIQUE_NAMES[technique], figures, flagged))
        row = report.summary_row("veach_mis", measured, "relative RMSE on the plates at equal time, "
                                                        "lights chosen uniformly")
        if row:
            rows.append(row)
    plates_ref = by_name.get("plates_reference")
    plates_dir = os.path.dirname(plates_ref.images[0]) if plates_ref and plates_ref.images else None
    plates_arrays = csv_arrays(read_pixels(os.path.join(plates_dir, "plates_reference.csv"))) if plates_dir else None
    plates_ref_mse = reference_errors(plates_arrays, plates_arrays["hit"])[0] if plates_arrays else None
    measured = []
    for name in ("plates_a_light_3spp", "plates_b_bsdf_3spp", "plates_c_mis_power_3spp"):
        figures = [report.SeedFigures((r.stats.get("error") or {}).get("rmse"), r.stats.get("seconds"))
                   for r in seed_runs(by_name, name) if r.stats]
        figures = [f for f in figures if f.error and f.seconds]
        flagged = plates_ref_mse is None or any(math.sqrt(plates_ref_mse) > FLAG_RATIO * f.error for f in figures)
        measured.append((name, figures, flagged))
    row = report.summary_row("orthogonal_plates", measured, "RMSE over the image")
    if row:
        rows.append(row)
    return rows
