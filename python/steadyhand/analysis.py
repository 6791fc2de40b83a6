"""The analysis of a table of runs (``steadyhand.load_experiment``, ``steadyhand.study``) as a researcher
does it: the paper's one-way ANOVA with Tukey's HSD, the within-subjects analysis (the repeated-measures
ANOVA on each participant's mean under each method, Mauchly's test and the Greenhouse-Geisser and
Huynh-Feldt corrections, paired comparisons with Holm's adjustment), and a linear mixed model
(statsmodels' ``MixedLM``: the method fixed, the participant random, the pathway fixed or random),
which takes every counted run, so that a table with runs missing (aborted, invalid, removed) is
analysed as it is.

One implementation: the ANOVAs, Tukey's HSD and the paired comparisons are the study report's own
C++ (``steadyhand.one_way_anova``, ``tukey_hsd``, ``repeated_measures_anova``, ``paired_comparisons``),
on the same runs in the same order, so that on a study's or a session's table they give
``summary.json``'s numbers. The runs that count are the report's: test runs whose status is valid or
degraded (the table's ``counted`` column where it has one).

numpy is all the module needs; ``mixed_model`` needs statsmodels and pandas
(``apt install python3-statsmodels python3-pandas``) and says so when they are missing.
"""

from __future__ import annotations

import math
import re
import warnings
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, TypedDict

import numpy

from . import _steadyhand
from .results import OneWayAnova, PairedComparison, RepeatedMeasuresAnova, TukeyPair

__all__ = ["METHOD_ORDER", "Analysis", "MixedEffect", "MixedModel", "OneWay", "WithinSubjects", "analyse",
           "counted", "format_analysis", "mixed_model", "one_way", "within_subjects", "without_runs"]

#: The methods in the report's order (the paper's five, then DFC6C).
METHOD_ORDER = ("UC", "DFC3T", "DFC3R", "FC6", "DFC6", "DFC6C")

Table = Mapping[str, Any]


class OneWay(TypedDict):
    """The paper's analysis of one metric: the counted runs of each method as independent groups."""
    metric: str
    methods: List[str]          #: the groups, in the report's order
    n: List[int]                #: runs in each group
    means: List[float]          #: each group's mean (the metric's unit)
    anova: OneWayAnova          #: steadyhand.one_way_anova of the groups
    tukey: List[TukeyPair]      #: steadyhand.tukey_hsd of the groups (a, b index `methods`)
    confidence: float           #: of Tukey's simultaneous intervals (0.95: 95 %)


class WithinSubjects(TypedDict):
    """The within-subjects analysis of one metric on the participant x method means."""
    metric: str
    methods: List[str]
    participants: List[str]     #: those with a counted run of every method, in natural order
    excluded: List[str]         #: those with a method missing: left out
    means: numpy.ndarray        #: (participants, methods): each one's mean over their counted runs
    rm_anova: Optional[RepeatedMeasuresAnova]  #: None when not computed
    paired: List[PairedComparison]             #: empty when not computed
    confidence: float           #: of the paired intervals (0.95: 95 %)
    not_computed: str           #: why not ("" when computed)


class MixedEffect(TypedDict):
    """One method's fixed effect in the mixed model: its difference from the reference method."""
    method: str
    estimate: float             #: the metric's unit
    se: float
    lo: float                   #: the `confidence` interval (Wald)
    hi: float
    z: float
    p: float


class MixedModel(TypedDict):
    """statsmodels' MixedLM of one metric over the counted runs."""
    metric: str
    formula: str
    reference: str              #: the method the effects are differences from
    pathway: Optional[str]      #: "fixed", "random" or None (not in the model)
    n_runs: int
    n_participants: int
    intercept: float            #: the reference method's mean (at the first pathway when fixed)
    effects: List[MixedEffect]  #: every other method, in the report's order
    participant_variance: float  #: the participant's random intercept's variance (unit squared)
    pathway_variance: float     #: pathway="random": the pathway's variance, else NaN
    residual_variance: float
    converged: bool
    warnings: List[str]         #: statsmodels' warnings during the fit
    confidence: float           #: of the effects' Wald intervals (0.95: 95 %)


class Analysis(TypedDict):
    """analyse(): the three analyses of one metric."""
    metric: str
    runs: int                   #: rows in the table
    counted: int                #: rows that count in the statistics
    one_way: OneWay
    within_subjects: WithinSubjects
    mixed: Optional[MixedModel]  #: None when statsmodels or pandas is missing (`mixed_error` says)
    mixed_error: str


def _columns(table: Any) -> Dict[str, numpy.ndarray]:
    """The table's columns as numpy arrays (a dict of arrays or a pandas DataFrame)."""
    if hasattr(table, "columns") and hasattr(table, "to_numpy"):
        return {str(c): table[c].to_numpy() for c in table.columns}
    return {str(k): numpy.asarray(v) for k, v in table.items() if numpy.ndim(v) == 1}


def _require(module: str, package: str) -> Any:
    try:
        return __import__(module)
    except ImportError as e:
        raise ImportError(f"steadyhand.analysis: {module} is needed for this: install {package} "
                          f"(apt install {package})") from e


def counted(table: Table) -> numpy.ndarray:
    """Which rows count in the statistics, as the report counts them: the table's ``counted`` column, or
    else (a table of ``steadyhand.study``) the test runs whose status is valid or degraded."""
    c = _columns(table)
    if "counted" in c:
        return numpy.asarray(c["counted"], dtype=bool)
    return (c["block"] == "test") & numpy.isin(c["status"], ["valid", "degraded"])


def without_runs(table: Table, fraction: float, seed: int = 1) -> Dict[str, numpy.ndarray]:
    """The table with round(fraction x its counted runs) of its counted runs removed at random (seeded:
    numpy's default_rng(seed)), as aborted or invalid runs would leave it: an unbalanced design."""
    if not 0.0 <= fraction < 1.0:
        raise ValueError(f"fraction: expected a value in [0, 1), got {fraction!r}")
    c = _columns(table)
    idx = numpy.flatnonzero(counted(c))
    drop = numpy.random.default_rng(seed).choice(idx, size=int(round(fraction * len(idx))), replace=False)
    keep = numpy.ones(len(next(iter(c.values()))), dtype=bool)
    keep[drop] = False
    return {k: v[keep] for k, v in c.items()}


def _natural_key(s: str) -> List[Any]:
    # As the report orders participants: numbers by value ("S2" before "S10").
    return [(0, int(t), "") if t.isdigit() else (1, 0, t) for t in re.split(r"(\d+)", s) if t]


def _mean(values: Sequence[float]) -> float:
    # Summed in order, as the report's stats::mean sums (so the means are its bits).
    s = 0.0
    for v in values:
        s += float(v)
    return s / len(values)


def _methods(methods: numpy.ndarray) -> List[str]:
    present = set(str(m) for m in methods)
    return [m for m in METHOD_ORDER if m in present] + sorted(present - set(METHOD_ORDER))


def _counted_columns(table: Table, metric: str) -> Dict[str, numpy.ndarray]:
    c = _columns(table)
    if metric not in c:
        raise ValueError(f"metric={metric!r}: not a column of the table (columns: {', '.join(sorted(c))})")
    if c[metric].dtype.kind not in "fiub":
        raise ValueError(f"metric={metric!r}: not a column of numbers")
    # A value not given (a questionnaire item not answered after some run: NaN) is no observation.
    keep = counted(c) & numpy.isfinite(c[metric].astype(float))
    return {k: v[keep] for k, v in c.items()}


def one_way(table: Table, metric: str = "mean_separation_mm", confidence: float = 0.95) -> OneWay:
    """The paper's one-way ANOVA of `metric` over the methods, and Tukey's HSD with `confidence`
    simultaneous intervals: the report's C++ (steadyhand.one_way_anova, steadyhand.tukey_hsd) on the
    counted runs of each method, in the table's order. ValueError with fewer than 2 methods."""
    c = _counted_columns(table, metric)
    methods = _methods(c["method"])
    groups = [[float(v) for v, m in zip(c[metric], c["method"]) if m == name] for name in methods]
    return OneWay(metric=metric, methods=methods, n=[len(g) for g in groups], means=[_mean(g) for g in groups],
                  anova=_steadyhand.one_way_anova(groups), tukey=_steadyhand.tukey_hsd(groups, confidence),
                  confidence=float(confidence))


def within_subjects(table: Table, metric: str = "mean_separation_mm", confidence: float = 0.95) -> WithinSubjects:
    """The report's within-subjects analysis of `metric`: each participant's mean over their counted runs
    of each method (a participant without a counted run of some method left out, and named), the
    repeated-measures ANOVA of those means (steadyhand.repeated_measures_anova) and the paired
    comparisons of every two methods with Holm's adjustment (steadyhand.paired_comparisons)."""
    c = _counted_columns(table, metric)
    methods = _methods(c["method"])
    people = sorted(set(str(p) for p in c["participant"]), key=_natural_key)
    cells: Dict[Tuple[str, str], List[float]] = {}
    for p, m, v in zip(c["participant"], c["method"], c[metric]):
        cells.setdefault((str(p), str(m)), []).append(float(v))
    rows: List[List[float]] = []
    participants: List[str] = []
    excluded: List[str] = []
    for p in people:
        if all((p, m) in cells for m in methods):
            participants.append(p)
            rows.append([_mean(cells[(p, m)]) for m in methods])
        else:
            excluded.append(p)
    why = ""
    if len(methods) < 2:
        why = "fewer than two methods"
    elif len(rows) < 2:
        why = "fewer than two participants with a counted run of every method"
    means = numpy.array(rows, dtype=float).reshape(len(rows), len(methods))
    return WithinSubjects(metric=metric, methods=methods, participants=participants, excluded=excluded, means=means,
                          rm_anova=None if why else _steadyhand.repeated_measures_anova(rows),
                          paired=[] if why else _steadyhand.paired_comparisons(rows, confidence), not_computed=why,
                          confidence=float(confidence))


def mixed_model(table: Table, metric: str = "mean_separation_mm", reference: str = "UC",
                pathway: Optional[str] = "fixed", confidence: float = 0.95, reml: bool = True) -> MixedModel:
    """A linear mixed model of `metric` over every counted run (statsmodels' MixedLM): the method a fixed
    effect (treatment contrasts against `reference`), a random intercept per participant, and the
    pathway a fixed effect (pathway="fixed"), a crossed random effect ("random": a variance component
    of its own beside the participant's, fitted as one group) or left out (None). Unbalanced data (runs
    missing) is taken as it is. Returns each method's effect with its Wald `confidence` interval and
    p, the variances and whether the fit converged. ImportError naming the package when statsmodels
    or pandas is missing; ValueError for a bad argument."""
    if pathway not in ("fixed", "random", None):
        raise ValueError(f"pathway={pathway!r}: expected 'fixed', 'random' or None")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence={confidence!r}: expected a value in (0, 1)")
    pandas = _require("pandas", "python3-pandas")
    _require("statsmodels", "python3-statsmodels")
    import statsmodels.formula.api as smf  # type: ignore

    c = _counted_columns(table, metric)
    methods = _methods(c["method"])
    if reference not in methods:
        raise ValueError(f"reference={reference!r}: not a method of the counted runs ({', '.join(methods)})")
    if len(methods) < 2:
        raise ValueError("the counted runs have fewer than two methods")
    df = pandas.DataFrame({"y": c[metric].astype(float), "method": c["method"].astype(str),
                           "participant": c["participant"].astype(str), "pathway": c["pathway"].astype(str)})
    fixed = f"y ~ C(method, Treatment(reference={reference!r}))"
    if pathway == "fixed":
        fixed += " + C(pathway)"
    caught: List[str] = []
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        if pathway == "random":
            # Crossed random effects: one group holding every run, a variance component each.
            model = smf.mixedlm(fixed, df, groups=numpy.ones(len(df)), re_formula="0",
                                vc_formula={"participant": "0 + C(participant)", "pathway": "0 + C(pathway)"})
        else:
            model = smf.mixedlm(fixed, df, groups=df["participant"])
        fit = model.fit(reml=reml)
        caught = [str(x.message) for x in w]
    ci = fit.conf_int(alpha=1.0 - confidence)
    effects: List[MixedEffect] = []
    for m in methods:
        if m == reference:
            continue
        name = f"C(method, Treatment(reference={reference!r}))[T.{m}]"
        effects.append(MixedEffect(method=m, estimate=float(fit.fe_params[name]), se=float(fit.bse_fe[name]),
                                   lo=float(ci.loc[name, 0]), hi=float(ci.loc[name, 1]),
                                   z=float(fit.tvalues[name]), p=float(fit.pvalues[name])))
    if pathway == "random":
        vc = dict(zip(model.exog_vc.names, numpy.asarray(fit.vcomp, dtype=float)))
        participant_var, pathway_var = vc["participant"], vc["pathway"]
    else:
        participant_var, pathway_var = float(numpy.asarray(fit.cov_re)[0, 0]), math.nan
    formula = fixed + (" + (1 | participant) + (1 | pathway)" if pathway == "random" else " + (1 | participant)")
    return MixedModel(metric=metric, formula=formula.replace("y ~", f"{metric} ~", 1), reference=reference,
                      pathway=pathway, n_runs=len(df), n_participants=int(df["participant"].nunique()),
                      intercept=float(fit.fe_params["Intercept"]), effects=effects,
                      participant_variance=float(participant_var), pathway_variance=float(pathway_var),
                      residual_variance=float(fit.scale), converged=bool(fit.converged), warnings=caught,
                      confidence=float(confidence))


def analyse(table: Table, metric: str = "mean_separation_mm", confidence: float = 0.95, reference: str = "UC",
            pathway: Optional[str] = "fixed") -> Analysis:
    """one_way, within_subjects and mixed_model of `metric` on the table. The mixed model is None (and
    `mixed_error` says what to install) when statsmodels or pandas is missing; the rest needs numpy."""
    c = _columns(table)
    mixed: Optional[MixedModel] = None
    error = ""
    try:
        mixed = mixed_model(c, metric, reference=reference, pathway=pathway, confidence=confidence)
    except ImportError as e:
        error = str(e)
    except numpy.linalg.LinAlgError as e:
        # A table the mixed model cannot fit (too few runs: a singular design) keeps the other two
        # analyses; mixed_error says why.
        error = f"the mixed model could not be fitted: {e}"
    return Analysis(metric=metric, runs=len(c["method"]), counted=int(counted(c).sum()),
                    one_way=one_way(c, metric, confidence), within_subjects=within_subjects(c, metric, confidence),
                    mixed=mixed, mixed_error=error)


def _p(p: float) -> str:
    return f"{p:.3g}" if p >= 1e-4 else f"{p:.1e}"


def _percent(confidence: float) -> str:
    # The level the intervals were computed at (0.95 -> "95 %", 0.975 -> "97.5 %").
    return f"{100.0 * confidence:.10g} %"


def format_analysis(a: Analysis) -> str:
    """The analysis as text: one section per analysis, every number with its unit's precision."""
    ow, ws, mm = a["one_way"], a["within_subjects"], a["mixed"]
    out = [f"{a['metric']}: {a['counted']} of {a['runs']} runs counted", "",
           "One-way ANOVA (the paper's: runs as independent)"]
    an = ow["anova"]
    out.append(f"  F({an['df'][0]:g}, {an['df'][1]:g}) = {an['F']:.3f}, p = {_p(an['p'])}, "
               f"eta2 = {an['partial_eta2']:.3f}")
    for m, n, mean in zip(ow["methods"], ow["n"], ow["means"]):
        out.append(f"  {m:6s} n = {n:3d}  mean = {mean:.4g}")
    out.append(f"  Tukey HSD (b - a, {_percent(ow['confidence'])} simultaneous interval, adjusted p):")
    for t in ow["tukey"]:
        out.append(f"    {ow['methods'][t['b']]:>6s} - {ow['methods'][t['a']]:<6s} {t['diff']:+.4g} "
                   f"[{t['lo']:+.4g}, {t['hi']:+.4g}]  p = {_p(t['p'])}")
    out += ["", "Repeated-measures ANOVA (participant x method means)"]
    if ws["excluded"]:
        out.append("  left out (a method without a counted run): " + ", ".join(ws["excluded"]))
    rm = ws["rm_anova"]
    if rm is None:
        out.append("  not computed: " + ws["not_computed"])
    else:
        gg, hf, mau = rm["greenhouse_geisser"], rm["huynh_feldt"], rm["mauchly"]
        out.append(f"  {rm['subjects']} participants: F({rm['df'][0]:g}, {rm['df'][1]:g}) = {rm['F']:.3f}, "
                   f"p = {_p(rm['p'])}, partial eta2 = {rm['partial_eta2']:.3f}")
        out.append(f"  Mauchly W = {mau['W']:.3g} (p = {_p(mau['p'])}), GG eps = {gg['epsilon']:.3f} "
                   f"(p = {_p(gg['p'])}), HF eps = {hf['epsilon']:.3f} (p = {_p(hf['p'])})")
        out.append(f"  paired (b - a, {_percent(ws['confidence'])} interval, Holm p, d_z):")
        for c in ws["paired"]:
            out.append(f"    {ws['methods'][c['b']]:>6s} - {ws['methods'][c['a']]:<6s} {c['diff']:+.4g} "
                       f"[{c['lo']:+.4g}, {c['hi']:+.4g}]  p_holm = {_p(c['p_holm'])}  d_z = {c['d_z']:+.2f}")
    out += ["", "Mixed model (statsmodels MixedLM)"]
    if mm is None:
        out.append("  not fitted: " + a["mixed_error"])
    else:
        out.append(f"  {mm['formula']}: {mm['n_runs']} runs, {mm['n_participants']} participants"
                   + ("" if mm["converged"] else " (did not converge)"))
        out.append(f"  intercept ({mm['reference']}) = {mm['intercept']:.4g}; participant variance "
                   f"{mm['participant_variance']:.4g}, residual {mm['residual_variance']:.4g}")
        out.append(f"  effects ({mm['reference']} as reference, {_percent(mm['confidence'])} Wald interval):")
        for e in mm["effects"]:
            out.append(f"    {e['method']:>6s} - {mm['reference']:<6s} {e['estimate']:+.4g} "
                       f"[{e['lo']:+.4g}, {e['hi']:+.4g}]  p = {_p(e['p'])}")
    return "\n".join(out)
