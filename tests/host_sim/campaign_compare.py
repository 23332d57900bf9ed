#!/usr/bin/python3
"""The comparison campaigns (compare_controllers = true, tools/campaign/specs/controllers.toml;
compare_estimators = true, specs/estimators.toml) end to end: each plan runs every platform
once by each controller (estimator) with everything else the same, bad comparison specs are
refused, and a small one of each run with the real stewart_sim gives a report with every
controller (estimator) side by side (a table, the slices, the figure).

    campaign_compare.py STEWART_SIM WORKDIR
"""
import copy
import os
import re
import shutil
import subprocess
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools", "campaign"))
import campaign_spec  # noqa: E402

TOOL = [sys.executable, os.path.join(ROOT, "tools", "campaign", "stewart_campaign.py")]
SPECS = os.path.join(ROOT, "tools", "campaign", "specs")
# axis, its table's names, its spec, the one run's default on the axis
AXES = (("controller", campaign_spec.CONTROLLERS, "controllers.toml", "fl-lqr"),
        ("estimator", campaign_spec.ESTIMATORS, "estimators.toml", "ekf"))


def check(cond, what):
    if not cond:
        sys.exit(f"FAIL: {what}")
    print(f"ok   {what}")


def sh(args):
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL: {args} exited {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p


sim, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)

for axis, table, spec_file, default in AXES:
    path = os.path.join(SPECS, spec_file)
    with open(path, "rb") as f:
        spec = campaign_spec.check_spec(tomllib.load(f))
    names = list(spec[f"{axis}s"])
    check(set(names) == set(table), f"{spec_file} names every {axis} of the table ({', '.join(table)})")

    # Each platform once per variant; the command lines differ by the axis's option alone
    # (the default estimator is no option at all).
    n = len(names)
    for k in range(6):
        runs = [campaign_spec.plan_run(spec, k * n + j) for j in range(n)]
        check([r[axis] for r in runs] == names, f"{axis}s, platform {k}: one run per {axis}, in the spec's order")
        bare = [" ".join(re.sub(rf"--{axis} \S+", "", " ".join(r["args"])).split()) for r in runs]
        check(len(set(bare)) == 1, f"{axis}s, platform {k}: the same seed, scenario, platform and fault for each")
        check(len({r["platform_index"] for r in runs}) == 1 and runs[0]["platform_index"] == k,
              f"{axis}s, platform {k}: its runs carry its index")
    check(campaign_spec.plan_run(spec, 0)["args"] != campaign_spec.plan_run(spec, n)["args"], "two platforms differ")

    for bad, why in ((dict(runs=spec["runs"] + 1), f"runs not a multiple of the {axis}s"),
                     ({f"{axis}s": {default: 1}}, f"a single {axis}"),
                     ({f"compare_{axis}s": "yes"}, "not a boolean")):
        s = copy.deepcopy(spec)
        s.update(bad)
        try:
            campaign_spec.check_spec(s)
        except campaign_spec.SpecError as e:
            check(f"compare_{axis}s" in str(e), f"refused: {why} ({e})")
        else:
            sys.exit(f"FAIL: accepted a comparison spec with {why}")

    # A small comparison, run for real: 2 platforms, short holds and steps, nothing to calibrate.
    small = os.path.join(work, f"small_{axis}s.toml")
    text = open(path).read()
    text = re.sub(r"^runs = \d+", f"runs = {2 * n}", text, flags=re.M)
    text = re.sub(r"^duration_s = .*", "duration_s = 3.0", text, flags=re.M)
    text = re.sub(r"^\[scenarios\]\n(.*\n)*?\n", "[scenarios]\nstep = 1\nhold = 1\n\n", text, flags=re.M)
    text = re.sub(r"^pot_offset_codes = .*", "pot_offset_codes = 0.0", text, flags=re.M)
    text = re.sub(r"^pot_span_error = .*", "pot_span_error = 0.0", text, flags=re.M)
    text = re.sub(r"^fraction = .*", "fraction = 0.0", text, flags=re.M)
    open(small, "w").write(text)
    out = os.path.join(work, f"{axis}s")
    manifest = os.path.join(out, "manifest.jsonl")
    os.makedirs(out)
    sh(TOOL + ["plan", small, "--out", manifest])
    sh(TOOL + ["run", manifest, "--jobs", "2", "--out", os.path.join(out, "results"), "--sim", sim])
    sh(TOOL + ["merge", manifest, "--results", os.path.join(out, "results"), "--out", os.path.join(out, "report"),
               "--sim", sim])
    report = open(os.path.join(out, "report", "report.md")).read()
    check(f"## {axis.capitalize()}s side by side" in report, f"the report has the {axis}s side by side")
    check(f"differ by the {axis} alone" in report, "it says the platforms are the same for each")
    head = next(line for line in report.splitlines() if line.startswith("| figure |") and f"`{names[0]}`" in line)
    check(all(f"`{c}`" in head for c in names), f"a column per {axis}")
    check(("| runs |" + " 2 |" * n) in report, "two runs each")
    check(re.search(r"^\| duty rms median / p95 \(effort\) \| 0\.\d+", report, re.M) is not None,
          "the control effort, from each run's duty_rms")
    check(re.search(r"^\| payload_mass_kg \| ", report, re.M) is not None or
          re.search(r"^\| scenario \| step \| ", report, re.M) is not None, "pass rates per slice")
    png = os.path.join(out, "report", "figures", f"{axis}s.png")
    check(os.path.getsize(png) > 10000, "the side-by-side figure")
print("all passed")
