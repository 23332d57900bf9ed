"""A campaign spec (TOML) and the manifest planned from it.

The spec states the spread of platforms and runs; `plan` fixes every value of every run,
its seed included, so that each run is one stewart_sim command line that reproduces it
alone. The manifest is JSON lines: a header, then one line per run.

Spec (tools/campaign/specs/default.toml is a commented example):
    name, runs, seed, profile          the campaign
    duration_s                         a number or a distribution (seconds per run)
    [scenarios]                        weights: step, sine, sine-paper, hold, random (a smooth
                                       trajectory in six axes drawn from the run's seed)
    [controllers]                      weights by name: the firmware's controller table
                                       (firmware/control/controller_table.hpp)
    compare_controllers                true: every platform drawn is run once by each
                                       controller of [controllers] (weights ignored), with the
                                       same seed, scenario, platform and fault: a comparison.
                                       runs counts every run, so it is a multiple of their number
    [estimators], compare_estimators   likewise the estimators (firmware/estimation/
                                       estimator_table.hpp; default ekf). Comparing both, each
                                       platform is run by every pair, controllers fastest
    [platform]                         distributions, each drawn once per run:
        payload_mass_kg, payload_offset_m (each axis), pot_offset_codes, pot_span_error,
        noise_scale, backlash_m, friction_n; calibrate = "never" | "always" |
        "when_pot_error" (calibrate first when the pots are off the nominal calibration)
    [faults]                           fraction (of runs with one injected fault), kinds
                                       (weights), start_s (distribution), end_margin_s
    [criteria]                         the pass criteria (campaign_judge.py); a table named
                                       by a scenario ([criteria.sine]) overrides them there;
                                       random runs take the sine's table unless they have one
A distribution is a number (fixed), {min, max} (uniform), {values = [...], weights = [...]}
(a choice) or {mean, sigma, min, max} (a normal clipped to [min, max]).
"""
import hashlib
import json
import os
import random
import re
import tomllib

SCENARIOS = ("step", "sine", "sine-paper", "hold", "random")


def _table_names(table_path, what):
    """The names of a firmware plug-in table, in id order, from its one list
    (`X(id, member, Class, "name", ...)` lines)."""
    with open(table_path, encoding="utf-8") as f:
        text = f.read()
    rows = re.findall(r'^\s*X\(\s*(\d+)\s*,\s*\w+\s*,\s*\w+\s*,\s*"([^"]+)"', text, re.MULTILINE)
    if not rows or [int(i) for i, _ in rows] != list(range(len(rows))):
        raise RuntimeError(f"{table_path}: no {what} list of ids 0, 1, 2, ... found")
    return tuple(name for _, name in rows)


_FIRMWARE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "firmware")


def controller_names(table_path=None):
    """The controllers' names, from STEWART_CONTROLLERS (control/controller_table.hpp)."""
    return _table_names(table_path or os.path.join(_FIRMWARE, "control", "controller_table.hpp"), "controller")


def estimator_names(table_path=None):
    """The estimators' names, from STEWART_ESTIMATORS (estimation/estimator_table.hpp)."""
    return _table_names(table_path or os.path.join(_FIRMWARE, "estimation", "estimator_table.hpp"), "estimator")


CONTROLLERS = controller_names()
ESTIMATORS = estimator_names()
FAULT_KINDS = ("imu_dropout", "imu_corrupt", "adc_spike", "open_pot", "stall", "slow_overrun", "link_garbage")
CHANNEL_KINDS = ("adc_spike", "open_pot", "stall")
# How long each kind lasts once injected (None: to the end), as stewart_soak injects them: a
# spike of two ticks, a corrupted burst, a second of garbage, half a second of a stuck background.
FAULT_DURATION_S = {"adc_spike": 0.002, "imu_corrupt": 0.05, "link_garbage": 1.0, "slow_overrun": 0.5}
# What stewart_sim accepts (its --help); a spec outside them is refused at plan time.
PLATFORM_LIMITS = {
    "payload_mass_kg": (0.0, 5.0),
    "payload_offset_m": (-0.5, 0.5),
    "pot_offset_codes": (0.0, 150.0),
    "pot_span_error": (0.0, 0.2),
    "noise_scale": (0.0, 10.0),
    "backlash_m": (0.0, 0.005),
    "friction_n": (0.0, 100.0),
}
PLATFORM_DEFAULTS = {
    "payload_mass_kg": 0.0, "payload_offset_m": 0.0, "pot_offset_codes": 0.0, "pot_span_error": 0.0,
    "noise_scale": 1.0, "backlash_m": 0.0003, "friction_n": 0.0,
}
CRITERIA_KEYS = ("e_t_final_max", "e_l_final_max", "hold_rate_rms_m_s_max", "hold_rate_rms_rad_s_max",
                 "hold_sign_changes_per_s_max", "detection", "no_unexpected_faults", "clean")
MAX_RUNS = 10_000_000


class SpecError(ValueError):
    pass


def _check_dist(where, d, lo, hi):
    """Checks a distribution; returns it normalised to a dict."""
    if isinstance(d, bool):
        raise SpecError(f"{where}: a number or a distribution, not {d!r}")
    if isinstance(d, (int, float)):
        d = {"value": float(d)}
    if not isinstance(d, dict):
        raise SpecError(f"{where}: a number or a distribution table, not {d!r}")
    keys = set(d)
    nums = []
    if keys == {"value"}:
        nums = [d["value"]]
    elif keys == {"min", "max"}:
        nums = [d["min"], d["max"]]
        if not d["min"] <= d["max"]:
            raise SpecError(f"{where}: min {d['min']} is above max {d['max']}")
    elif keys in ({"values"}, {"values", "weights"}):
        nums = list(d["values"])
        if not nums:
            raise SpecError(f"{where}: values is empty")
        w = d.get("weights", [1.0] * len(nums))
        if len(w) != len(nums) or any(not isinstance(x, (int, float)) or x < 0 for x in w) or sum(w) <= 0:
            raise SpecError(f"{where}: weights must be as many non-negative numbers as values, not all 0")
    elif keys == {"mean", "sigma", "min", "max"}:
        nums = [d["mean"], d["min"], d["max"]]
        if not (isinstance(d["sigma"], (int, float)) and d["sigma"] >= 0 and d["min"] <= d["max"]):
            raise SpecError(f"{where}: sigma must be >= 0 and min <= max")
    else:
        raise SpecError(f"{where}: a distribution is value, {{min, max}}, {{values[, weights]}} or "
                        f"{{mean, sigma, min, max}}; got keys {sorted(keys)}")
    for x in nums:
        if isinstance(x, bool) or not isinstance(x, (int, float)) or x != x:
            raise SpecError(f"{where}: {x!r} is not a number")
        if lo is not None and not lo <= x <= hi:
            raise SpecError(f"{where}: {x} is outside {lo}..{hi}")
    return d


def _draw(rng, d):
    if "value" in d:
        return float(d["value"])
    if "values" in d:
        return float(rng.choices(d["values"], weights=d.get("weights"))[0])
    if "mean" in d:
        return min(d["max"], max(d["min"], rng.gauss(d["mean"], d["sigma"])))
    return rng.uniform(d["min"], d["max"])


def _check_weights(where, table, allowed):
    if not isinstance(table, dict) or not table:
        raise SpecError(f"[{where}]: a table of weights, at least one")
    for k, w in table.items():
        if k not in allowed:
            raise SpecError(f"[{where}]: unknown '{k}' ({', '.join(allowed)})")
        if isinstance(w, bool) or not isinstance(w, (int, float)) or w < 0:
            raise SpecError(f"[{where}]: the weight of {k} must be a non-negative number")
    if sum(table.values()) <= 0:
        raise SpecError(f"[{where}]: the weights are all 0")
    return table


def load_spec(path):
    """Reads and checks a spec; SpecError names what is wrong."""
    try:
        with open(path, "rb") as f:
            raw = f.read()
        spec = tomllib.loads(raw.decode("utf-8"))
    except OSError as e:
        raise SpecError(f"{path}: {e.strerror}") from e
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise SpecError(f"{path}: not TOML: {e}") from e
    return check_spec(spec), hashlib.sha256(raw).hexdigest()


def check_spec(spec):
    known = {"name", "description", "runs", "seed", "profile", "duration_s", "scenarios", "controllers",
             "compare_controllers", "estimators", "compare_estimators", "platform", "faults", "criteria"}
    for k in spec:
        if k not in known:
            raise SpecError(f"unknown key '{k}' ({', '.join(sorted(known))})")
    name = spec.get("name")
    if not isinstance(name, str) or not name or not all(c.isalnum() or c in "-_" for c in name):
        raise SpecError("name: letters, digits, '-' and '_' only (it names the runs)")
    runs = spec.get("runs")
    if isinstance(runs, bool) or not isinstance(runs, int) or not 1 <= runs <= MAX_RUNS:
        raise SpecError(f"runs: an integer 1..{MAX_RUNS}")
    seed = spec.get("seed", 1)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise SpecError("seed: a non-negative integer")
    if spec.get("profile", "default") not in ("default", "paper"):
        raise SpecError("profile: default or paper")
    _check_dist("duration_s", spec.get("duration_s", 10.0), 0.5, 3600.0)
    _check_weights("scenarios", spec.get("scenarios", {"step": 1}), SCENARIOS)
    _check_weights("controllers", spec.get("controllers", {"fl-lqr": 1}), CONTROLLERS)
    _check_weights("estimators", spec.get("estimators", {"ekf": 1}), ESTIMATORS)
    for axis in ("controllers", "estimators"):
        compare = spec.get(f"compare_{axis}", False)
        if not isinstance(compare, bool):
            raise SpecError(f"compare_{axis}: true or false")
        if compare and len(spec.get(axis, DEFAULT_CHOICE[axis])) < 2:
            raise SpecError(f"compare_{axis}: [{axis}] names at least two")
    n = variants_per_platform(spec)
    if runs % n != 0:
        axes = " and ".join(f"compare_{a}" for a in ("controllers", "estimators") if spec.get(f"compare_{a}"))
        raise SpecError(f"{axes}: runs ({runs}) is a multiple of the variants compared on each platform ({n})")
    platform = spec.get("platform", {})
    if not isinstance(platform, dict):
        raise SpecError("[platform] must be a table")
    for k, v in platform.items():
        if k == "calibrate":
            if v not in ("never", "always", "when_pot_error"):
                raise SpecError("platform.calibrate: never, always or when_pot_error")
            continue
        if k not in PLATFORM_LIMITS:
            raise SpecError(f"platform: unknown '{k}' ({', '.join(PLATFORM_LIMITS)}, calibrate)")
        _check_dist(f"platform.{k}", v, *PLATFORM_LIMITS[k])
    faults = spec.get("faults", {})
    if not isinstance(faults, dict):
        raise SpecError("[faults] must be a table")
    for k in faults:
        if k not in ("fraction", "kinds", "start_s", "end_margin_s"):
            raise SpecError(f"faults: unknown '{k}' (fraction, kinds, start_s, end_margin_s)")
    fraction = faults.get("fraction", 0.0)
    if isinstance(fraction, bool) or not isinstance(fraction, (int, float)) or not 0 <= fraction <= 1:
        raise SpecError("faults.fraction: 0..1")
    if fraction > 0:
        _check_weights("faults.kinds", faults.get("kinds", {}), FAULT_KINDS)
    _check_dist("faults.start_s", faults.get("start_s", {"min": 1.0, "max": 5.0}), 0.0, 3600.0)
    margin = faults.get("end_margin_s", 1.0)
    if isinstance(margin, bool) or not isinstance(margin, (int, float)) or not 0 <= margin <= 60:
        raise SpecError("faults.end_margin_s: 0..60 seconds")
    criteria = spec.get("criteria", {})
    if not isinstance(criteria, dict):
        raise SpecError("[criteria] must be a table")
    def check_criteria(where, table, nested):
        for k, v in table.items():
            if nested and k in SCENARIOS:
                if not isinstance(v, dict):
                    raise SpecError(f"{where}.{k}: a table of criteria for the {k} scenario")
                check_criteria(f"{where}.{k}", v, False)
                continue
            if k not in CRITERIA_KEYS:
                raise SpecError(f"{where}: unknown '{k}' ({', '.join(CRITERIA_KEYS)}"
                                f"{', or a scenario' if nested else ''})")
            if k.endswith("_max"):
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
                    raise SpecError(f"{where}.{k}: a positive number")
            elif not isinstance(v, bool):
                raise SpecError(f"{where}.{k}: true or false")

    check_criteria("criteria", criteria, True)
    return spec


DEFAULT_CHOICE = {"controllers": {"fl-lqr": 1}, "estimators": {"ekf": 1}}


def variants_per_platform(spec):
    """How many runs each platform drawn has: the product of the compared axes' sizes."""
    n = 1
    for axis in ("controllers", "estimators"):
        if spec.get(f"compare_{axis}", False):
            n *= len(spec.get(axis, DEFAULT_CHOICE[axis]))
    return n


def plan_run(spec, index):
    """Every value of run `index`, from the campaign seed and the index alone. Comparing, runs
    k n .. k n + n - 1 are platform k, one per variant (controllers fastest, then
    estimators): all drawn from k."""
    ctl = spec.get("controllers", {"fl-lqr": 1})
    est = spec.get("estimators", {"ekf": 1})
    compare = spec.get("compare_controllers", False)
    compare_est = spec.get("compare_estimators", False)
    n = variants_per_platform(spec)
    draw = index // n if compare or compare_est else index
    variant = index % n
    rng = random.Random(spec.get("seed", 1) * 1_000_003 + draw)
    duration = _draw(rng, _check_dist("duration_s", spec.get("duration_s", 10.0), None, None))
    scen = spec.get("scenarios", {"step": 1})
    scenario = rng.choices(list(scen), weights=list(scen.values()))[0]
    if compare:
        controller = list(ctl)[variant % len(ctl)]
        variant //= len(ctl)
    else:
        controller = rng.choices(list(ctl), weights=list(ctl.values()))[0]
    platform = spec.get("platform", {})
    p = {}
    for k, default in PLATFORM_DEFAULTS.items():
        d = _check_dist(k, platform.get(k, default), None, None)
        if k == "payload_offset_m":
            p[k] = [round(_draw(rng, d), 6) for _ in range(3)]
        else:
            p[k] = round(_draw(rng, d), 9)
    run = {"index": index, "id": f"{spec['name']}-{index:06d}", "scenario": scenario,
           "controller": controller, "duration_s": round(duration, 3), "seed": rng.getrandbits(31)}
    run.update(p)
    if compare or compare_est:
        run["platform_index"] = draw
    cal = platform.get("calibrate", "when_pot_error")
    run["calibrate"] = cal == "always" or (cal == "when_pot_error" and (p["pot_offset_codes"] > 0 or
                                                                        p["pot_span_error"] > 0))
    faults = spec.get("faults", {})
    run["fault"] = None
    if rng.random() < faults.get("fraction", 0.0):
        kinds = faults["kinds"]
        kind = rng.choices(list(kinds), weights=list(kinds.values()))[0]
        latest = max(0.0, run["duration_s"] - faults.get("end_margin_s", 1.0))
        start = min(latest, _draw(rng, _check_dist("start", faults.get("start_s", {"min": 1.0, "max": 5.0}),
                                                   None, None)))
        ev = kind + (f":{rng.randrange(6)}" if kind in CHANNEL_KINDS else "") + f"@{start:.3f}"
        if FAULT_DURATION_S.get(kind) is not None:
            ev += f"+{FAULT_DURATION_S[kind]}"
        run["fault"] = ev
    # Drawn last, and only when there is a choice: a spec without estimators plans as before.
    if compare_est:
        run["estimator"] = list(est)[variant % len(est)]
    elif len(est) > 1:
        run["estimator"] = rng.choices(list(est), weights=list(est.values()))[0]
    else:
        run["estimator"] = next(iter(est))
    run["args"] = sim_args(spec, run)
    return run


def sim_args(spec, run):
    """The stewart_sim arguments that run `run` (without the program's own path)."""
    a = ["--scenario", run["scenario"], "--duration", f"{run['duration_s']:g}", "--seed", str(run["seed"]),
         "--controller", run["controller"], "--profile", spec.get("profile", "default")]
    if run.get("estimator", "ekf") != "ekf":
        a += ["--estimator", run["estimator"]]
    if run["payload_mass_kg"] > 0:
        a += ["--payload-mass", f"{run['payload_mass_kg']:g}",
              "--payload-offset", ",".join(f"{x:g}" for x in run["payload_offset_m"])]
    if run["pot_offset_codes"] > 0 or run["pot_span_error"] > 0:
        a += ["--pot-error", f"{run['pot_offset_codes']:g},{run['pot_span_error']:g}"]
    if run["calibrate"]:
        a += ["--calibrate"]
    if run["noise_scale"] != 1.0:
        a += ["--noise-scale", f"{run['noise_scale']:g}"]
    a += ["--backlash", f"{run['backlash_m']:g}"]
    if run["friction_n"] > 0:
        a += ["--friction", f"{run['friction_n']:g}"]
    if run["fault"]:
        a += ["--faults", run["fault"]]
    return a + ["--quiet"]


def write_manifest(spec, spec_sha, path):
    header = {"manifest": 1, "campaign": spec["name"], "runs": spec["runs"], "spec_sha256": spec_sha,
              "spec": spec}
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(json.dumps(header, sort_keys=True) + "\n")
        for i in range(spec["runs"]):
            f.write(json.dumps(plan_run(spec, i), sort_keys=True) + "\n")
    os.replace(tmp, path)
    return header


def manifest_id(header):
    """What ties results to their manifest: the campaign and its spec."""
    return f"{header['campaign']}:{header['spec_sha256'][:16]}"


def read_manifest(path):
    """(header, runs); SpecError on anything that is not a whole manifest."""
    try:
        with open(path) as f:
            lines = f.read().split("\n")
    except OSError as e:
        raise SpecError(f"{path}: {e.strerror}") from e
    if lines and lines[-1] == "":
        lines.pop()
    try:
        header = json.loads(lines[0]) if lines else None
    except json.JSONDecodeError:
        header = None
    if not isinstance(header, dict) or header.get("manifest") != 1:
        raise SpecError(f"{path}: not a campaign manifest (stewart_campaign plan writes one)")
    runs = []
    for n, line in enumerate(lines[1:], start=2):
        try:
            r = json.loads(line)
        except json.JSONDecodeError as e:
            raise SpecError(f"{path}:{n}: not JSON ({e.msg})") from e
        if not isinstance(r, dict) or r.get("index") != len(runs) or not isinstance(r.get("args"), list):
            raise SpecError(f"{path}:{n}: expected run {len(runs)} with its args")
        runs.append(r)
    if len(runs) != header.get("runs"):
        raise SpecError(f"{path}: {len(runs)} runs, the header says {header.get('runs')} (cut short?)")
    return header, runs


def parse_shard(text):
    """'K/N' with 1 <= K <= N: runs whose index is K-1 modulo N."""
    try:
        k, n = (int(x) for x in text.split("/"))
    except ValueError:
        raise SpecError(f"--shard wants K/N, got '{text}'") from None
    if not 1 <= k <= n:
        raise SpecError(f"--shard {text}: K must be 1..N")
    return k, n
