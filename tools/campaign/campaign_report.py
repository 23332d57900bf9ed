"""The report of a merged campaign: report.md and report.html with PNG figures.

Pass rates per criterion and per slice (scenario, payload, calibration error, sensor noise,
friction, fault kind), distributions and CDFs of e_t and e_l, the hold figures, the fault
detection delays per kind, and the worst runs with the command that reproduces each. Given
a second campaign's merged results it shows both side by side. Debian's python3-matplotlib,
no display needed.
"""
import html
import json
import math
import os
import shlex

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import campaign_judge  # noqa: E402
import campaign_spec  # noqa: E402

COLOURS = ("#1f77b4", "#d62728")


def read_merged(path):
    """(header, records) of a merged results.jsonl (stewart_campaign merge writes it)."""
    try:
        with open(path) as f:
            lines = [line for line in f.read().split("\n") if line]
        header = json.loads(lines[0])
        records = [json.loads(line) for line in lines[1:]]
    except (OSError, IndexError, json.JSONDecodeError) as e:
        raise ValueError(f"{path}: not a merged results file ({e})") from e
    if "manifest" not in header or len(records) != header.get("runs"):
        raise ValueError(f"{path}: not a whole merged results file")
    return header, records


def _quantile(xs, q):
    xs = sorted(xs)
    if not xs:
        return float("nan")
    pos = q * (len(xs) - 1)
    lo = int(math.floor(pos))
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (xs[hi] - xs[lo]) * (pos - lo)


def _rate(ok, n):
    return f"{ok}/{n} ({100.0 * ok / n:.1f} %)" if n else "n/a"


def _num(x, unit=""):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    return f"{x:.4g}{unit}"


def _bins(values, edges, fmt):
    """Label of each value's bin, edges ascending."""
    out = []
    for v in values:
        k = 0
        while k + 1 < len(edges) - 1 and v >= edges[k + 1]:
            k += 1
        out.append(f"{fmt(edges[k])}-{fmt(edges[k + 1])}")
    return out


def _slices(records):
    """[(slice name, [label per record])]."""
    runs = [r["run"] for r in records]
    sl = [("scenario", [r["scenario"] for r in runs]),
          ("controller", [r["controller"] for r in runs])]
    if len({r.get("estimator", "ekf") for r in runs}) > 1:
        sl.append(("estimator", [r.get("estimator", "ekf") for r in runs]))

    def spread(key, edges, fmt):
        vals = [r[key] for r in runs]
        if len(set(vals)) <= 4:
            if len(set(vals)) > 1:
                sl.append((key, [fmt(v) for v in vals]))
        else:
            # The last bin ends at the largest value drawn, not at the edge beyond it.
            top = max(vals)
            edges = [e for e in edges if e < top] + [top]
            sl.append((key, _bins(vals, edges, fmt)))

    spread("payload_mass_kg", [0, 0.5, 1.0, 2.0, 3.0], lambda x: f"{x:g} kg")
    spread("pot_offset_codes", [0, 50, 100], lambda x: f"{x:.0f}")
    spread("noise_scale", [0, 1.0, 2.0], lambda x: f"{x:g}x")
    spread("friction_n", [0, 5, 10, 20], lambda x: f"{x:.0f} N")
    spread("backlash_m", [0, 0.0002, 0.0004], lambda x: f"{x * 1e3:.2f} mm")
    sl.append(("fault", [(r["fault"] or "none").split(":")[0].split("@")[0] for r in runs]))
    return sl


class Page:
    """Blocks that render both as Markdown and as HTML."""

    def __init__(self):
        self.blocks = []

    def h(self, level, text):
        self.blocks.append(("h", level, text))

    def p(self, text):
        self.blocks.append(("p", text))

    def table(self, head, rows):
        self.blocks.append(("table", head, rows))

    def img(self, path, alt):
        self.blocks.append(("img", path, alt))

    def code(self, text):
        self.blocks.append(("code", text))

    def markdown(self):
        out = []
        for b in self.blocks:
            if b[0] == "h":
                out.append("#" * b[1] + " " + b[2])
            elif b[0] == "p":
                out.append(b[1])
            elif b[0] == "table":
                out.append("| " + " | ".join(b[1]) + " |")
                out.append("|" + "---|" * len(b[1]))
                out += ["| " + " | ".join(str(c).replace("|", "\\|") for c in row) + " |" for row in b[2]]
            elif b[0] == "img":
                out.append(f"![{b[2]}]({b[1]})")
            elif b[0] == "code":
                out.append("```\n" + b[1] + "\n```")
            out.append("")
        return "\n".join(out)

    def html(self, title):
        e = html.escape
        out = [f"<!doctype html><html><head><meta charset='utf-8'><title>{e(title)}</title><style>"
               "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}"
               "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;"
               "text-align:left;font-size:14px}pre{background:#f4f4f4;padding:8px;overflow-x:auto}"
               "img{max-width:100%}</style></head><body>"]
        for b in self.blocks:
            if b[0] == "h":
                out.append(f"<h{b[1]}>{e(b[2])}</h{b[1]}>")
            elif b[0] == "p":
                out.append(f"<p>{e(b[1]).replace('`', '')}</p>")
            elif b[0] == "table":
                out.append("<table><tr>" + "".join(f"<th>{e(c)}</th>" for c in b[1]) + "</tr>")
                out += ["<tr>" + "".join(f"<td>{e(str(c)).replace('`', '')}</td>" for c in row) + "</tr>"
                        for row in b[2]]
                out.append("</table>")
            elif b[0] == "img":
                out.append(f"<p><img src='{e(b[1])}' alt='{e(b[2])}'></p>")
            elif b[0] == "code":
                out.append(f"<pre>{e(b[1])}</pre>")
        out.append("</body></html>")
        return "\n".join(out)


def _tracked(records, key):
    return [r["summary"][key] for r in records if r["verdict"].get("tracking") is not None]


def _held(records, key):
    return [r["summary"]["hold"][key] for r in records if r["verdict"].get("hold") is not None]


def _cdf(ax, xs, label, colour, log=True):
    xs = sorted(x for x in xs if x is not None)
    if not xs:
        return
    if log:
        xs = [max(x, 1e-9) for x in xs]
    ax.step(xs, [(i + 1) / len(xs) for i in range(len(xs))], where="post", label=f"{label} ({len(xs)} runs)",
            color=colour)
    if log:
        ax.set_xscale("log")
    ax.set_ylim(0, 1.02)
    ax.set_ylabel("fraction of runs")
    ax.grid(True, alpha=0.3)


def _figures(out, sets, crit, spec_criteria):
    """sets: [(label, records)]; writes the PNGs, returns their names."""
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    names = []

    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    for col, (key, limit, unit) in enumerate((("e_t_final", crit["e_t_final_max"], "m + rad"),
                                              ("e_l_final", crit["e_l_final_max"], "m"))):
        for (label, recs), colour in zip(sets, COLOURS):
            xs = [max(x, 1e-9) for x in _tracked(recs, key)]
            if xs:
                lo, hi = math.log10(min(xs)), math.log10(max(xs))
                edges = [10 ** (lo + (hi - lo + 1e-9) * i / 30) for i in range(31)]
                axes[0][col].hist(xs, bins=edges, alpha=0.55, label=label, color=colour)
            _cdf(axes[1][col], xs, label, colour)
        axes[0][col].set_xscale("log")
        axes[0][col].set_ylabel("runs")
        axes[0][col].set_title(f"{key} of the runs no fault stopped ({unit})")
        own = {sc: t[f"{key}_max"] for sc, t in spec_criteria.items() if isinstance(t, dict) and f"{key}_max" in t}
        for ax in (axes[0][col], axes[1][col]):
            ax.axvline(limit, color="k", ls="--", lw=1, label=f"criterion {limit:g}")
            for sc, v in sorted(own.items()):
                ax.axvline(v, color="k", ls=":", lw=1, label=f"criterion, {sc}: {v:g}")
            ax.legend(fontsize=8)
        axes[1][col].set_xlabel(f"{key} ({unit})")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "figures", "errors.png"), dpi=90)
    plt.close(fig)
    names.append(("errors.png", "Distributions and CDFs of e_t and e_l at the end of each run"))

    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for ax, (key, limit, unit) in zip(axes, (("rate_rms_m_s", crit["hold_rate_rms_m_s_max"], "m/s"),
                                             ("rate_rms_rad_s", crit["hold_rate_rms_rad_s_max"], "rad/s"),
                                             ("duty_sign_changes_per_s_max", crit["hold_sign_changes_per_s_max"],
                                              "1/s"))):
        for (label, recs), colour in zip(sets, COLOURS):
            _cdf(ax, _held(recs, key), label, colour, log=key != "duty_sign_changes_per_s_max")
        ax.axvline(limit, color="k", ls="--", lw=1, label=f"criterion {limit:g}")
        ax.set_xlabel(f"hold {key} ({unit})")
        ax.legend(fontsize=8)
    fig.suptitle("Holding still: the last stretch of each run at rest")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "figures", "holds.png"), dpi=90)
    plt.close(fig)
    names.append(("holds.png", "CDFs of the hold figures"))

    fig, ax = plt.subplots(figsize=(9, 3.8))
    # Every kind that must raise a fault, its delay counted from when it became detectable
    # (at once, but a stall: once the firmware asks its leg to move, fault_spec.hpp), and the
    # deadline from then.
    kinds = sorted({e["kind"] for _, recs in sets for r in recs
                    for e in (r.get("summary") or {}).get("injected", []) if e.get("expected")})
    for s, ((label, recs), colour) in enumerate(zip(sets, COLOURS)):
        for k, kind in enumerate(kinds):
            ds = [_after_due(e) * 1e3 for r in recs for e in (r.get("summary") or {}).get("injected", [])
                  if e["kind"] == kind and e["detected_after_s"] is not None and _after_due(e) is not None]
            if ds:
                y = k + (s - 0.5 * (len(sets) - 1)) * 0.25
                ax.plot(ds, [y + 0.05 * ((i % 5) - 2) for i in range(len(ds))], "o", ms=3, alpha=0.5,
                        color=colour, label=label if k == 0 else None)
    for k, kind in enumerate(kinds):
        dl = [(e["deadline_s"] - (e.get("due_after_s") or 0.0)) * 1e3 for _, recs in sets for r in recs
              for e in (r.get("summary") or {}).get("injected", []) if e["kind"] == kind and e.get("deadline_s")]
        if dl:
            ax.plot([max(dl)] * 2, [k - 0.4, k + 0.4], "k--", lw=1, label="deadline" if k == 0 else None)
    ax.set_yticks(range(len(kinds)))
    ax.set_yticklabels(kinds)
    ax.set_xscale("log")  # 2 ms for an open pot, seconds for a stall
    ax.set_xlabel("detection delay after the fault became detectable (ms)")
    ax.set_title("Fault detection delay per kind (each dot a run)")
    if kinds:
        ax.legend(fontsize=8)
    ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "figures", "detection.png"), dpi=90)
    plt.close(fig)
    names.append(("detection.png", "Fault detection delays per fault kind"))

    label0, recs0 = sets[0]
    rows = []
    for name, labels in _slices(recs0):
        for lab in sorted(set(labels)):
            idx = [i for i, x in enumerate(labels) if x == lab]
            rows.append((f"{name}: {lab}", [sum(1 for i in idx if recs[i]["pass"]) / len(idx) for _, recs in sets],
                         len(idx)))
    fig, ax = plt.subplots(figsize=(9, 0.28 * len(rows) + 1.2))
    for s, ((label, _), colour) in enumerate(zip(sets, COLOURS)):
        h = 0.8 / len(sets)
        ax.barh([i + (s - 0.5 * (len(sets) - 1)) * h for i in range(len(rows))],
                [100 * r[1][s] for r in rows], height=h, color=colour, label=label)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([f"{r[0]} ({r[2]})" for r in rows], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlim(0, 100)
    ax.set_xlabel("runs that pass every criterion (%)")
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "figures", "pass_rates.png"), dpi=90)
    plt.close(fig)
    names.append(("pass_rates.png", "Pass rate per slice"))
    return names


def _variant_axes(records):
    """Which of the controller and the estimator differ between the campaign's runs."""
    runs = [r["run"] for r in records]
    return [axis for axis in ("controller", "estimator") if len({r.get(axis, "ekf") for r in runs}) > 1]


def _variant(run, axes):
    """A run's column in the side-by-side section: its controller, its estimator, or both."""
    return " + ".join(run.get(axis, "ekf") for axis in axes)


def _side_by_side(pg, out, records, spec, crit):
    """Every controller (or estimator, or pair) of the campaign side by side: its pass rates,
    errors, effort and faults, per slice of the spread, and the distributions drawn over
    each other."""
    varying = _variant_axes(records)
    if not varying:
        return
    names = []
    for r in records:
        if _variant(r["run"], varying) not in names:
            names.append(_variant(r["run"], varying))
    by = {c: [r for r in records if _variant(r["run"], varying) == c] for c in names}
    what = " and ".join(f"{a}s" for a in varying)
    pg.h(2, f"{what[0].upper()}{what[1:]} side by side")
    if all(spec.get(f"compare_{a}s") for a in varying):
        pg.p(f"Every platform was run once by each {' + '.join(varying)}, with the same seed, scenario, platform and "
             f"fault: {len(records) // len(names)} platforms, so the columns differ by the {' and '.join(varying)} "
             f"alone.")
    else:
        pg.p(f"The {' and '.join(varying)} were drawn per run: the columns see different platforms (compare_"
             f"{varying[0]}s = true in the spec runs each platform by every one).")

    def q(recs, key, p, held=False):
        xs = _held(recs, key) if held else _tracked(recs, key)
        xs = [x for x in xs if x is not None]
        return _quantile(xs, p) if xs else None

    def effort(recs, p):
        xs = [r["summary"]["duty_rms"] for r in recs if r.get("summary") and "duty_rms" in r["summary"]]
        return _quantile(xs, p) if xs else None

    rows = [["runs"] + [str(len(by[c])) for c in names],
            ["pass every criterion"] + [_rate(sum(1 for r in by[c] if r["pass"]), len(by[c])) for c in names]]
    for cr in ("tracking", "estimation", "hold", "detection", "no_unexpected_faults"):
        row = [cr]
        for c in names:
            app = [r for r in by[c] if r["verdict"].get(cr) is not None]
            row.append(_rate(sum(1 for r in app if r["verdict"][cr]), len(app)))
        rows.append(row)
    for key in ("e_t_final", "e_t_rms", "e_l_final"):
        rows.append([f"{key} median / p95"] + [f"{_num(q(by[c], key, 0.5))} / {_num(q(by[c], key, 0.95))}"
                                                for c in names])
    rows.append(["duty rms median / p95 (effort)"] + [f"{_num(effort(by[c], 0.5))} / {_num(effort(by[c], 0.95))}"
                                                      for c in names])
    rows.append(["hold: rate rms median (m/s)"] + [_num(q(by[c], "rate_rms_m_s", 0.5, held=True)) for c in names])
    rows.append(["runs with an unexpected fault"] + [
        _rate(sum(1 for r in by[c] if (r.get("summary") or {}).get("unexpected_faults")), len(by[c])) for c in names])
    pg.table(["figure"] + [f"`{c}`" for c in names], rows)

    pg.p("Pass rates (every criterion) per slice of the spread:")
    rows = []
    for sname, labels in _slices(records):
        if sname in varying:
            continue
        for lab in sorted(set(labels)):
            row = [sname, lab]
            for c in names:
                recs = [r for r, l in zip(records, labels) if l == lab and _variant(r["run"], varying) == c]
                row.append(_rate(sum(1 for r in recs if r["pass"]), len(recs)) if recs else "-")
            rows.append(row)
    pg.table(["slice", "value"] + [f"`{c}`" for c in names], rows)

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"]
    # Estimators differ in what they estimate: their panels are the estimation error's.
    first = "e_l" if "estimator" in varying else "e_t"
    for k, c in enumerate(names):
        col = colours[k % len(colours)]
        _cdf(axes[0], _tracked(by[c], f"{first}_final"), c, col)
        _cdf(axes[1], _tracked(by[c], f"{first}_rms"), c, col)
        _cdf(axes[2], [r["summary"]["duty_rms"] for r in by[c] if r.get("summary") and "duty_rms" in r["summary"]],
             c, col, log=False)
    axes[0].axvline(crit[f"{first}_final_max"], color="k", ls="--", lw=0.8)
    for ax, title in zip(axes, (f"{first}_final (m + rad)", f"{first}_rms (m + rad)", "duty rms (effort)")):
        ax.set_title(title)
        ax.legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    figure = f"figures/{'_'.join(f'{a}s' for a in varying)}.png"
    fig.savefig(os.path.join(out, figure), dpi=110)
    plt.close(fig)
    pg.img(figure, f"the distributions of {first}_final, {first}_rms and duty rms, per {' + '.join(varying)}")


def _after_due(e):
    """Seconds from when an injected event became detectable to its detection (None: never due)."""
    if e.get("detected_after_s") is None:
        return None
    due = e.get("due_after_s")
    if due is None and e.get("deadline_s") is None:
        return None
    return e["detected_after_s"] - (due or 0.0)


def reproduce(sim, rec):
    return " ".join(shlex.quote(x) for x in [sim] + rec["run"]["args"])


def write_report(out, header, records, sim, label, other=None, other_label="other"):
    spec = header["spec"]
    crit = campaign_judge.criteria_of(spec)
    sets = [(label, records)]
    if other is not None:
        o_header, o_records = other
        for r in o_records:
            if "verdict" not in r:
                raise ValueError("the other campaign's results have no verdicts (merge them first)")
        sets.append((other_label, o_records))
    pg = Page()
    n = len(records)
    passed = sum(1 for r in records if r["pass"])
    sim_s = sum((r.get("summary") or {}).get("sim_s", 0.0) + (r.get("summary") or {}).get("boot_s", 0.0)
                for r in records)
    cal_s = sum((r.get("summary") or {}).get("calibration", {}).get("duration_s", 0.0) for r in records)
    run_wall = sum(r["timing"].get("elapsed_s", 0.0) for r in records)
    starts = [r["timing"]["started_at"] for r in records if "started_at" in r["timing"]]
    ends = [r["timing"]["started_at"] + r["timing"].get("elapsed_s", 0.0) for r in records if "started_at" in r["timing"]]
    hosts = sorted({r["timing"].get("host", "?") for r in records})
    pg.h(1, f"Campaign {header['campaign']}")
    pg.p(f"{spec.get('description', '').strip()}")
    pg.p(f"{n} runs, {passed} pass every criterion ({100.0 * passed / n:.1f} %). Manifest {campaign_spec.manifest_id(header)}.")
    span = (max(ends) - min(starts)) if starts else 0.0
    pg.table(["figure", "value"], [
        ["simulated", f"{sim_s / 3600:.2f} h, of which {cal_s / 3600:.2f} h calibrating (boot and calibration "
                      "before each scenario included)"],
        ["run time, summed over runs", f"{run_wall / 3600:.3f} h: {sim_s / max(run_wall, 1e-9):.1f} simulated hours per hour of one run slot"],
        ["first start to last end", f"{span / 60:.1f} min on {len(hosts)} host(s) ({', '.join(hosts[:4])}): "
                                    f"{sim_s / max(span, 1e-9):.1f} simulated hours per wall hour"],
    ])
    pg.h(2, "Pass rates per criterion")
    pg.p("A criterion applies to a run or not: tracking, estimation and hold to the runs no fault stopped, detection to the "
         "runs with a fault that must be detected by a deadline (its threshold plus 20 ms).")
    own = {k: v for k, v in spec.get("criteria", {}).items() if isinstance(v, dict)}
    if own:
        pg.p("Per scenario: " + "; ".join(f"{sc}: " + ", ".join(f"{k} {v}" for k, v in sorted(t.items()))
                                          for sc, t in sorted(own.items())) + ".")
    head = ["criterion", "what"] + [f"{lab}: passed/applicable" for lab, _ in sets]
    what = {
        "completed": "booted, armed, ran to the end (and calibrated when asked)",
        "tracking": f"e_t_final <= {crit['e_t_final_max']:g} (m + rad)",
        "estimation": f"e_l_final <= {crit['e_l_final_max']:g} (the EKF's error)",
        "hold": f"rate rms <= {crit['hold_rate_rms_m_s_max']:g} m/s and {crit['hold_rate_rms_rad_s_max']:g} rad/s, "
                f"duty reversals <= {crit['hold_sign_changes_per_s_max']:g}/s",
        "detection": "each injected fault raised by its deadline, and first",
        "no_unexpected_faults": "no fault that no injection explains",
        "clean": "no NaN, no firmware heap allocation, no slow-step overrun (unless injected)",
    }
    rows = []
    for c in campaign_judge.CRITERIA:
        row = [c, what[c]]
        for _, recs in sets:
            app = [r for r in recs if r["verdict"].get(c) is not None]
            row.append(_rate(sum(1 for r in app if r["verdict"][c]), len(app)))
        rows.append(row)
    row = ["all", "every criterion that applies"]
    for _, recs in sets:
        row.append(_rate(sum(1 for r in recs if r["pass"]), len(recs)))
    rows.append(row)
    pg.table(head, rows)
    if other is not None:
        mine = {r["id"]: r["pass"] for r in records}
        theirs = {r["id"]: r["pass"] for r in other[1]}
        common = sorted(set(mine) & set(theirs))
        worse = [i for i in common if theirs[i] and not mine[i]]
        better = [i for i in common if mine[i] and not theirs[i]]
        pg.p(f"Run for run over the {len(common)} runs both campaigns have: {len(worse)} pass in {other_label} and "
             f"fail in {label}, {len(better)} the other way round" +
             (f" (first: {', '.join(worse[:5])})." if worse else "."))
    _side_by_side(pg, out, records, spec, crit)
    pg.h(2, "Tracking and holding")
    for name, alt in _figures(out, sets, crit, spec.get("criteria", {})):
        if name == "errors.png":
            pg.img(f"figures/{name}", alt)
            rows = []
            for key in ("e_t_final", "e_l_final", "e_t_rms", "e_l_rms"):
                row = [key]
                for _, recs in sets:
                    xs = _tracked(recs, key)
                    row.append(f"{_num(_quantile(xs, 0.5))} / {_num(_quantile(xs, 0.95))} / {_num(max(xs) if xs else None)}")
                rows.append(row)
            pg.table(["figure"] + [f"{lab}: median / p95 / max" for lab, _ in sets], rows)
        elif name == "holds.png":
            pg.img(f"figures/{name}", alt)
        elif name == "detection.png":
            pg.h(2, "Fault detection")
            pg.img(f"figures/{name}", alt)
            rows = []
            kinds = sorted({e["kind"] for r in records for e in (r.get("summary") or {}).get("injected", [])})
            for kind in kinds:
                ev = [e for r in records for e in (r.get("summary") or {}).get("injected", []) if e["kind"] == kind]
                judged = [e for e in ev if e.get("deadline_s")]
                must = [e for e in ev if e.get("expected")]
                raised = [e for e in must if e["detected_after_s"] is not None]
                on_time = [e for e in judged if e["detected_after_s"] is not None and
                           e["detected_after_s"] <= e["deadline_s"]]
                ds = [_after_due(e) * 1e3 for e in judged if e["detected_after_s"] is not None]
                deadline = judged[0]["deadline_s"] - (judged[0].get("due_after_s") or 0.0) if judged else None
                rows.append([kind, len(ev), f"{len(raised)}/{len(must)}" if must else "counted only",
                             f"{len(on_time)}/{len(judged)}" if must else "",
                             _num(_quantile(ds, 0.5), " ms"), _num(_quantile(ds, 0.95), " ms"),
                             _num(max(ds) if ds else None, " ms"), _num(deadline * 1e3, " ms") if judged else "none"])
            pg.table(["kind", "injected", "raised/must raise", "on time/due", "median", "p95", "max",
                      "deadline"], rows)
            pg.p("Delays and deadlines count from when the fault became detectable: at once, but a stall "
                 "once the firmware asks its jammed leg to move (2 mm); a stall never asked to move is "
                 "not due, and is not judged.")
        elif name == "pass_rates.png":
            pg.h(2, "Pass rates per slice")
            pg.img(f"figures/{name}", alt)
            rows = []
            for sname, labels in _slices(records):
                for lab in sorted(set(labels)):
                    idx = [i for i, x in enumerate(labels) if x == lab]
                    rows.append([sname, lab, len(idx), _rate(sum(1 for i in idx if records[i]["pass"]), len(idx))])
            pg.table(["slice", "bin", "runs", "pass every criterion"], rows)
    pg.h(2, "Worst runs")
    failing = [r for r in records if not r["pass"]]
    pg.p(f"{len(failing)} runs fail a criterion" + (" (the first 15 by index)." if len(failing) > 15 else ".") +
         " Each command reproduces its run alone, bit for bit.")
    rows = []
    for r in failing[:15]:
        bad = [c for c, v in r["verdict"].items() if v is False]
        why = r.get("error") or ", ".join(bad)
        if "detection" in bad:
            why += ": " + "; ".join(f"{e['kind']} after {_num(e['detected_after_s'])} s (by {e['deadline_s']:g})"
                                    for e in r["summary"]["injected"] if e.get("deadline_s"))
        if r.get("summary") and r["summary"].get("unexpected_faults"):
            why += " (" + ", ".join(r["summary"]["unexpected_faults"]) + ")"
        rows.append([r["id"], why, "`" + reproduce(sim, r) + "`"])
    if rows:
        pg.table(["run", "fails", "reproduce"], rows)
    tracked = sorted((r for r in records if r["verdict"].get("tracking") is not None),
                     key=lambda r: -r["summary"]["e_t_final"])
    rows = [[r["id"], _num(r["summary"]["e_t_final"]), _num(r["summary"]["e_l_final"]), r["run"]["scenario"],
             "`" + reproduce(sim, r) + "`"] for r in tracked[:5]]
    if rows:
        pg.p("The five largest e_t_final of the runs no fault stopped:")
        pg.table(["run", "e_t_final", "e_l_final", "scenario", "reproduce"], rows)
    pg.h(2, "Spec")
    pg.code(json.dumps(spec, indent=1, sort_keys=True))
    md = os.path.join(out, "report.md")
    with open(md, "w") as f:
        f.write(pg.markdown())
    with open(os.path.join(out, "report.html"), "w") as f:
        f.write(pg.html(f"Campaign {header['campaign']}"))
    return md
