"""reference_error: an error measured against a reference, and how far the reference can be trusted.

A reference R of a pixel's true value mu is itself a Monte Carlo estimate. An image A measured
against it (--ref: stats "error" and "convergence") has, averaged over pixels and channels,

    E[MSE_measured] = E[(A - R)^2] = MSE_true(A) + Var[R],

for A and R independent: the reference's variance inflates every error measured against it, most
for the best images. Every render's stats carry its own noise, "noise_rmse": the square root of the
mean over pixels and channels of the per-pixel variance of the mean, s^2 / n, from the film's
Welford statistics (common/image/film.hpp). For a reference it estimates sqrt(Var[R]), and

    RMSE_true(A) ~ sqrt(RMSE_measured^2 - noise_rmse(R)^2)        (corrected_rmse)

is the report's estimate of A's own error. The per-pixel variance is right for independent samples;
for stratified or Sobol samples it overestimates the error of their mean, and light tracing's
splats have none, so such a reference (showcase Reference(noise="twin")) has a twin, a second
render with another seed measured against it: E[RMSE(twin - R)^2] = 2 Var[R], so its RMSE /
sqrt(2) is R's (reference_noise). The report prints three figures beside each other: the RMSE as
measured, the reference's own RMSE, and the corrected RMSE (efficiencies and slopes use the
corrected one), and flags an error where the reference's RMSE exceeds FLAG_RATIO (a quarter) of
the RMSE measured against it: there Var[R] is over 1/16 of the measured MSE, and the figure is
partly the reference's. A reference without a noise estimate (a light-traced or 1-spp image, or
one without stats) is flagged too: nothing vouches for it.

The rule every report build enforces (weak_references): a reference has at least REFERENCE_FACTOR
(16) times the samples per pixel of every image compared with it, so that for the same estimator
its RMSE is at most a quarter of theirs. A report whose reference is weaker fails: showcase.py
prints each violation and exits 1. Showcase references declared with showcase.Reference get their
spp from the runs compared with them (their factor, >= 16, times the most spp), so they meet the
rule by construction.

API (stable; report modules use it):
    REFERENCE_FACTOR, FLAG_RATIO          16, 0.25
    required_spp(run_spps) -> int         REFERENCE_FACTOR x the largest
    reference_stats(path) -> dict|None    the stats JSON beside a reference image (same stem)
    reference_noise(path) -> float|None   the reference's own RMSE (its twin's, else noise_rmse)
    noise_source(path) -> str             how reference_noise knows it, in words
    measured(run) -> Measured|None        the run's RMSE against its --ref and the reference's noise
    Measured.rmse, .reference_rmse, .corrected, .flagged
    Measured.cells() -> [3 HTML cells]    measured RMSE, reference RMSE, corrected RMSE (flagged)
    corrected_rmse(rmse, reference_rmse)
    corrected_curve(points, reference_rmse) -> points with "rmse" corrected (for slopes and plots)
    is_flagged(rmse, reference_rmse)
    weak_references(runs) -> [message]    every violation of the 16x rule among the runs
    HEADER, NOTE                          the three columns' titles and the paragraph that explains them
"""

import dataclasses
import html
import json
import math
import os

REFERENCE_FACTOR = 16
FLAG_RATIO = 0.25
FLAG = "&#9873;"  # the flag mark in a table cell

HEADER = ["RMSE vs reference", "reference's own RMSE", "RMSE, reference noise removed"]
NOTE = ("<p class=\"note\">Errors are against a reference that is itself a Monte Carlo estimate, "
        "so the RMSE as measured includes its noise: E[MSE<sub>measured</sub>] = MSE<sub>true</sub> + "
        "Var[reference]. Beside each error: the reference's own RMSE (from its per-pixel variance, or, for "
        "stratified, Sobol and light-traced references, from a second render with another seed) and the "
        "corrected RMSE, sqrt(RMSE<sub>measured</sub><sup>2</sup> - RMSE<sub>reference</sub><sup>2</sup>), "
        "which the efficiencies and slopes use. Every reference "
        f"has at least {REFERENCE_FACTOR}x the samples per pixel of the images compared with it; "
        f"{FLAG} marks an error where the reference's RMSE exceeds {FLAG_RATIO:g} of the RMSE "
        "measured against it (or is unknown): there the figure is partly the reference's noise.</p>")


def required_spp(run_spps):
    """The samples per pixel a reference needs for runs of these spp: REFERENCE_FACTOR x the most."""
    return REFERENCE_FACTOR * max(run_spps)


def corrected_rmse(rmse, reference_rmse):
    """sqrt(rmse^2 - reference_rmse^2), 0 when the reference's noise explains all of it; rmse when
    the reference's noise is unknown."""
    if rmse is None:
        return None
    if reference_rmse is None:
        return rmse
    return math.sqrt(max(rmse * rmse - reference_rmse * reference_rmse, 0.0))


def is_flagged(rmse, reference_rmse):
    """True where the reference's RMSE is unknown or exceeds FLAG_RATIO of the measured RMSE."""
    return reference_rmse is None or rmse is None or reference_rmse > FLAG_RATIO * rmse


def corrected_curve(points, reference_rmse):
    """Convergence points ({spp, seconds, rmse}) with each rmse corrected; points whose corrected
    rmse is 0 are left out (no logarithm)."""
    out = []
    for p in points:
        c = corrected_rmse(p.get("rmse"), reference_rmse)
        if c:
            out.append(dict(p, rmse=c))
    return out


def reference_stats(path):
    """The stats JSON written beside a reference image (OUT/<stem>.json for OUT/<stem>.exr), or None."""
    if not path:
        return None
    try:
        with open(os.path.splitext(path)[0] + ".json", encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def reference_noise(path):
    """The reference's own RMSE: from its twin (<stem>.twin.json, a render with another seed and
    --ref the reference: its RMSE / sqrt 2) when there is one, else its stats' noise_rmse; None when
    neither is known."""
    twin = reference_stats(os.path.splitext(path)[0] + ".twin.exr") if path else None
    rmse = ((twin or {}).get("error") or {}).get("rmse")
    if rmse is not None:
        return rmse / math.sqrt(2.0)
    return (reference_stats(path) or {}).get("noise_rmse")


def noise_source(path):
    """How reference_noise(path) was estimated, in words for the report."""
    if path and os.path.exists(os.path.splitext(path)[0] + ".twin.json"):
        return "from a second render with another seed (RMSE between the two / sqrt 2)"
    return "from its per-pixel variance"


@dataclasses.dataclass(frozen=True)
class Measured:
    rmse: float                      # against the reference, as measured
    reference_rmse: float = None     # the reference's own noise_rmse; None: unknown

    @property
    def corrected(self):
        return corrected_rmse(self.rmse, self.reference_rmse)

    @property
    def flagged(self):
        return is_flagged(self.rmse, self.reference_rmse)

    def cells(self, digits=4):
        """Three table cells: the measured RMSE (flagged), the reference's RMSE, the corrected RMSE."""
        ref = "unknown" if self.reference_rmse is None else f"{self.reference_rmse:.{digits}g}"
        mark = (f' <span class="flag" title="the reference\'s RMSE exceeds {FLAG_RATIO:g} of this error">'
                f"{FLAG}</span>" if self.flagged else "")
        return [f"{self.rmse:.{digits}g}{mark}", html.escape(ref), f"{self.corrected:.{digits}g}"]


def measured(run, stats=None):
    """The Measured error of a run (a showcase RunResult, or `stats` of one of its seeds) against its
    --ref, or None when it measured no error."""
    s = stats if stats is not None else (run.stats or {})
    rmse = (s.get("error") or {}).get("rmse")
    if rmse is None:
        return None
    return Measured(rmse, reference_noise(run.reference))


def weak_references(runs):
    """Messages for every run (and every seed of it) whose reference breaks the 16x rule or cannot
    be checked (no stats beside the reference image)."""
    messages = []
    for run in runs:
        if not run.reference or run.error:
            continue
        ref = reference_stats(run.reference)
        if not ref or not ref.get("spp"):
            messages.append(f"run {run.name}: reference {run.reference} has no stats (no spp to check)")
            continue
        spps = [s.get("spp") or 0 for s in (getattr(run, "replicas", None) or [run.stats or {}])]
        if ref["spp"] < REFERENCE_FACTOR * max(spps):
            messages.append(f"run {run.name}: reference {os.path.basename(run.reference)} has {ref['spp']} spp, "
                            f"fewer than {REFERENCE_FACTOR} x the run's {max(spps)}")
    return messages
