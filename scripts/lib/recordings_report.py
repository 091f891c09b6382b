#!/usr/bin/python3
"""Tables of scripts/recordings.sh's results.tsv (imupos against the plain strapdown on every
recording): BROAD per trial, per category, pooled and per half; PyShoe per walk and pooled;
the x-io loop. Standard library only.

  recordings_report.py RESULTS.tsv            markdown on stdout
  recordings_report.py RESULTS.tsv --summary  key value lines (the recording tier's checks)
  recordings_report.py RESULTS.tsv --targets  issue 15's targets, met or not (markdown)

BROAD: the data README's metric, the median over onsets of the displacement error h s after
each onset; a trial's ratio is plain / imupos (above 1: imupos better). PyShoe: the mean 2-D
error after the best rotation about z; a walk never aligned counts as a failure (infinite).
Halves: the trials of each set in name order, alternately A and B: choose on one, confirm on
the other.
"""
import math
import re
import sys

HORIZONS = ["0.5", "1", "2", "3", "5"]
INF = float("inf")


def num(s):
    try:
        return float(s)
    except ValueError:
        return math.nan


def median(xs):
    xs = sorted(x for x in xs if not math.isnan(x))
    if not xs:
        return math.nan
    n = len(xs)
    if n % 2:
        return xs[n // 2]
    a, b = xs[n // 2 - 1], xs[n // 2]
    return INF if INF in (a, b) else (a + b) / 2


def category(trial):
    c = re.sub(r"^\d+_", "", trial)
    c = re.sub(r"_with_breaks", "", c)
    c = re.sub(r"_([A-C]|\d+cm)$", "", c)
    return "disturbed (taps, magnets)" if c.startswith("disturbed") else c.replace("_", " ")


def read(path):
    onsets, incl, foot, loop = {}, {}, {}, {}
    for line in open(path):
        f = line.split()
        if not f:
            continue
        if f[0] == "onset":
            onsets.setdefault(f[1], {}).setdefault(f[2], {})[f[3]] = [num(x) for x in f[4:9]]
        elif f[0] == "incl":
            incl.setdefault(f[1], {})[f[2]] = num(f[3])
        elif f[0] == "foot":
            foot.setdefault(f[1], {})[f[2]] = dict(zip(
                ["err", "rows", "valid", "aligned", "recall", "precision", "longest"],
                [num(x) for x in f[3:10]]))
        elif f[0] == "loop":
            loop.setdefault(f[1], {})[f[2]] = (num(f[3]), num(f[4]))
    return onsets, incl, foot, loop


def paired(onsets, trials):
    """Onsets found by both, paired by rest end: lists of (imupos errors, plain errors)."""
    pairs = []
    for t in trials:
        by = onsets.get(t, {})
        for key, e in by.get("imupos", {}).items():
            p = by.get("plain", {}).get(key)
            if p is not None:
                pairs.append((e, p))
    return pairs


def medians(pairs, which):
    return [median([pr[which][h] for pr in pairs]) for h in range(len(HORIZONS))]


def ratio(p, i):
    return p / i if i > 0 and not math.isinf(i) else 0.0


def fmt(x, d=4):
    if math.isinf(x):
        return "never aligned"
    return "—" if math.isnan(x) else f"{x:.{d}f}"


def halves(names):
    s = sorted(names)
    return s[0::2], s[1::2]


def broad_rows(label, pairs):
    mi, mp = medians(pairs, 0), medians(pairs, 1)
    cells = " | ".join(f"{fmt(a)} / {fmt(b)} ({ratio(b, a):.2f}x)" for a, b in zip(mi, mp))
    return f"| {label} | {len(pairs)} | {cells} |"


def summary(onsets, incl, foot, loop):
    trials = sorted(onsets)
    out = {}
    pairs = paired(onsets, trials)
    mi, mp = medians(pairs, 0), medians(pairs, 1)
    for h, a, b in zip(HORIZONS, mi, mp):
        out[f"broad_pooled_ratio_{h}s"] = ratio(b, a)
        out[f"broad_pooled_imupos_{h}s"] = a
    worst, worst_at, worse_trials = INF, "-", 0
    for t in trials:
        tp = paired(onsets, [t])
        if not tp:
            continue
        ti, tq = medians(tp, 0), medians(tp, 1)
        ratios = [ratio(tq[h], ti[h]) for h in range(1, len(HORIZONS))]
        worse_trials += any(r < 1 / 1.5 for r in ratios)
        r = min(ratios)
        if r < worst:
            worst, worst_at = r, f"{t}@{HORIZONS[1 + ratios.index(r)]}s"
    out["broad_worst_trial_ratio"] = worst
    out["broad_worst_trial"] = worst_at
    out["broad_trials_worse_than_1.5x"] = worse_trials
    inc = [v["imupos"] for v in incl.values() if "imupos" in v]
    out["broad_incl_rmse_mean_deg"] = sum(inc) / len(inc) if inc else math.nan
    walks = sorted(foot)
    errs = [foot[w]["imupos"]["err"] for w in walks if "imupos" in foot[w]]
    out["pyshoe_walks"] = len(errs)
    out["pyshoe_median_m"] = median(errs)
    out["pyshoe_worst_m"] = max(errs) if errs else math.nan
    out["pyshoe_never_aligned"] = sum(1 for e in errs if math.isinf(e))
    late = [w for w in walks if foot[w]["imupos"]["aligned"] > 2.0 or math.isnan(foot[w]["imupos"]["aligned"])]
    out["pyshoe_aligned_after_2s"] = len(late)
    out["pyshoe_walks_worse_than_plain"] = sum(
        1 for w in walks if "imupos" in foot[w] and "plain" in foot[w]
        and not foot[w]["imupos"]["err"] <= foot[w]["plain"]["err"])
    for name, v in loop.items():
        if "imupos" in v:
            out[f"{name}_loop_m"], out[f"{name}_loop_horizontal_m"] = v["imupos"]
    return out


def report(onsets, incl, foot, loop):
    L = []
    trials = sorted(onsets)
    head = " | ".join(f"{h} s" for h in HORIZONS)
    sep = "|---" * (len(HORIZONS) + 2) + "|"
    if trials:
        L.append("### BROAD: displacement error after each onset (m), imupos / plain (plain ÷ imupos)\n")
        L.append("Median over the onsets both found (paired by the rest's end). Above 1x imupos is "
                 "better; a trial below 0.67x (worse than 1.5x the plain strapdown) from 1 s on "
                 "breaks the never-worse rule and is marked.\n")
        L.append(f"| trial | onsets | {head} | inclination RMSE imupos / plain (°) |")
        L.append(sep + "---|")
        for t in trials:
            tp = paired(onsets, [t])
            if not tp:
                L.append(f"| {t} | 0 | " + " | ".join("—" for _ in HORIZONS) + " | — |")
                continue
            mi, mp = medians(tp, 0), medians(tp, 1)
            cells = []
            for h, (a, b) in enumerate(zip(mi, mp)):
                r = ratio(b, a)
                mark = " **worse**" if h >= 1 and r < 1 / 1.5 else ""
                cells.append(f"{fmt(a)} / {fmt(b)} ({r:.2f}x){mark}")
            inc = incl.get(t, {})
            L.append(f"| {t} | {len(tp)} | " + " | ".join(cells) +
                     f" | {fmt(inc.get('imupos', math.nan), 2)} / {fmt(inc.get('plain', math.nan), 2)} |")
        L.append("")
        L.append("**Pooled** (median over the onsets of the trials in each row):\n")
        L.append(f"| set | onsets | {head} |")
        L.append(sep)
        cats = {}
        for t in trials:
            cats.setdefault(category(t), []).append(t)
        for c in sorted(cats):
            L.append(broad_rows(f"{c} ({', '.join(x.split('_')[0] for x in cats[c])})",
                                paired(onsets, cats[c])))
        a, b = halves(trials)
        L.append(broad_rows("half A (" + ", ".join(x.split("_")[0] for x in a) + ")", paired(onsets, a)))
        L.append(broad_rows("half B (" + ", ".join(x.split("_")[0] for x in b) + ")", paired(onsets, b)))
        L.append(broad_rows("**all trials**", paired(onsets, trials)))
        L.append("")
    walks = sorted(foot)
    if walks:
        L.append("### PyShoe foot-mounted walks: mean 2-D error (m), foot profile\n")
        L.append("PyShoe's metric; a walk never aligned is a failure. Stance recall / precision: "
                 "the rows called still against the truth-tuned zero-velocity labels (scoring "
                 "only, never an input).\n")
        L.append("| walk | imupos | plain | aligned at (s) | valid rows | stance recall / precision | longest without a stance (s) |")
        L.append("|---|---|---|---|---|---|---|")
        for w in walks:
            i, p = foot[w].get("imupos", {}), foot[w].get("plain", {})
            share = i["valid"] / i["rows"] if i.get("rows") else math.nan
            L.append(f"| {w} | {fmt(i['err'], 3)} | {fmt(p.get('err', math.nan), 3)} | "
                     f"{fmt(i['aligned'], 2)} | {share:.0%} | {fmt(i['recall'], 2)} / "
                     f"{fmt(i['precision'], 2)} | {fmt(i['longest'], 2)} |")
        a, b = halves(walks)
        for label, ws in (("half A", a), ("half B", b), ("**all walks**", walks)):
            L.append(f"| {label} median | {fmt(median([foot[w]['imupos']['err'] for w in ws]), 3)} | "
                     f"{fmt(median([foot[w]['plain']['err'] for w in ws]), 3)} | | | | |")
        L.append("")
    for name, v in sorted(loop.items()):
        L.append(f"### {name}: loop closure (m), foot profile\n")
        L.append("| estimator | 3-D | horizontal |\n|---|---|---|")
        for est in ("imupos", "plain"):
            if est in v:
                L.append(f"| {est} | {fmt(v[est][0])} | {fmt(v[est][1])} |")
        L.append("")
    return "\n".join(L)


def targets(onsets, incl, foot, loop):
    s = summary(onsets, incl, foot, loop)
    trans = paired(onsets, [t for t in onsets if "translation" in t])
    tr = medians(trans, 0) if trans else [math.nan] * len(HORIZONS)
    rows = []

    def row(what, value, ok):
        rows.append(f"| {what} | {value} | {'met' if ok else '**not met**'} |")

    for h, i in (("2", 2), ("3", 3), ("5", 4)):
        r = s[f"broad_pooled_ratio_{h}s"]
        row(f"BROAD pooled, {h} s: at least 2x better than the plain strapdown", f"{r:.2f}x", r >= 2)
    for h, i, lim in (("2", 2, 0.013), ("3", 3, 0.02), ("5", 4, 0.08)):
        row(f"BROAD translation onsets, {h} s: <= {lim} m", fmt(tr[i]), tr[i] <= lim)
    n = s["broad_trials_worse_than_1.5x"]
    row("no BROAD trial worse than 1.5x the plain strapdown from 1 s",
        f"{n} trials (worst {s['broad_worst_trial']}: {s['broad_worst_trial_ratio']:.2f}x)", n == 0)
    inc = s["broad_incl_rmse_mean_deg"]
    row("BROAD inclination RMSE during motion <= 0.8 deg (mean over trials)", f"{inc:.2f} deg", inc <= 0.8)
    m = s["pyshoe_median_m"]
    row("PyShoe median mean 2-D error <= 0.06 m (stretch 0.045)", fmt(m, 3) + " m", m <= 0.06)
    na = s["pyshoe_never_aligned"] + s["pyshoe_aligned_after_2s"]
    row("every PyShoe walk aligned (here: within 2 s)", f"{na} not", na == 0)
    x = s.get("xio_short_walk_loop_m", math.nan)
    row("x-io short walk loop <= 0.05 m", fmt(x, 3) + " m", x <= 0.05)
    return ("### Targets (issue 15)\n\n| target | measured | |\n|---|---|---|\n" + "\n".join(rows))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    data = read(sys.argv[1])
    if "--targets" in sys.argv[2:]:
        print(targets(*data))
    elif "--summary" in sys.argv[2:]:
        for k, v in summary(*data).items():
            print(k, v if isinstance(v, str) else (f"{v:.6g}" if isinstance(v, float) else v))
    else:
        print(report(*data))


if __name__ == "__main__":
    main()
