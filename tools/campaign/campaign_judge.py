"""Each run judged against the campaign's criteria.

A criterion applies to a run or not (None); a run passes when every criterion that applies
passes. The fault judgment itself (which fault an injection must raise, by when, and which
raised faults nobody injected) is the firmware side's, in stewart_sim's summary (the same
functions stewart_soak judges by, host_sim/sil/fault_spec.hpp); here it is only read.
"""

# Applied when the spec's [criteria] does not say otherwise.
DEFAULT_CRITERIA = {
    "e_t_final_max": 0.01,               # m + rad, docs/architecture.md 9
    "e_l_final_max": 0.005,              # m
    "hold_rate_rms_m_s_max": 1e-3,
    "hold_rate_rms_rad_s_max": 5e-3,
    "hold_sign_changes_per_s_max": 2.0,
    "detection": True,
    "no_unexpected_faults": True,
    "clean": True,
}
CRITERIA = ("completed", "tracking", "estimation", "hold", "detection", "no_unexpected_faults", "clean")


# A scenario without a criteria table of its own is judged like the one it resembles: the
# random trajectories move all the time, as the sinusoid does.
JUDGED_LIKE = {"random": "sine"}


def criteria_of(spec, scenario=None):
    """The criteria, with the scenario's own table ([criteria.sine]) over the common ones."""
    given = spec.get("criteria", {})
    c = dict(DEFAULT_CRITERIA)
    c.update({k: v for k, v in given.items() if not isinstance(v, dict)})
    if scenario is not None:
        c.update(given.get(scenario, given.get(JUDGED_LIKE.get(scenario, ""), {})))
    return c


def judge(summary, crit):
    """{criterion: True | False | None} for one run's stewart_sim summary (None: no summary)."""
    if summary is None:
        return {k: (False if k == "completed" else None) for k in CRITERIA}
    injected = summary.get("injected", [])
    raised = summary.get("faults", [])
    out = {"completed": bool(summary.get("ok"))}
    # Tracking and holding are judged on runs that no fault stopped.
    calm = not raised
    if calm and out["completed"]:
        out["tracking"] = summary["e_t_final"] <= crit["e_t_final_max"]
        out["estimation"] = summary["e_l_final"] <= crit["e_l_final_max"]
    else:
        out["tracking"] = out["estimation"] = None
    h = summary.get("hold")
    if calm and out["completed"] and h is not None:
        out["hold"] = (h["rate_rms_m_s"] <= crit["hold_rate_rms_m_s_max"] and
                       h["rate_rms_rad_s"] <= crit["hold_rate_rms_rad_s_max"] and
                       h["duty_sign_changes_per_s_max"] <= crit["hold_sign_changes_per_s_max"])
    else:
        out["hold"] = None
    judged = [e for e in injected if e.get("deadline_s") is not None]
    if crit["detection"] and judged:
        out["detection"] = all(e["detected_after_s"] is not None and e["detected_after_s"] <= e["deadline_s"]
                               and e["first"] for e in judged)
    else:
        out["detection"] = None
    out["no_unexpected_faults"] = (not summary.get("unexpected_faults")) if crit["no_unexpected_faults"] else None
    if crit["clean"]:
        overrun_injected = any(e["kind"] == "slow_overrun" for e in injected)
        out["clean"] = (not summary.get("non_finite") and summary.get("fw_heap_allocs", 0) == 0 and
                        (overrun_injected or summary.get("deadline_overruns", 0) == 0))
    else:
        out["clean"] = None
    return out


def passed(verdict):
    return all(v is not False for v in verdict.values())
