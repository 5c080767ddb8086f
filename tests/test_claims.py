"""The claims scorecard (scenarios.analysis: claims, claim_stats, choice_claim, effect_sizes, scorecard,
scorecard_render): one passing and one failing fixture per claim, the not-testable cases, and
claims.md / claims.json written by the report of a tiny real sweep."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from scenarios.analysis import claim_stats, claims, scorecard_render
from scenarios.analysis.choice_claim import claim_e
from scenarios.analysis.scorecard import scorecard, seed_set

REPO = Path(__file__).resolve().parents[1]
ACTIONS = ("ApproachE", "ApproachEp", "AvoidObstacle", "ReloadE", "ReloadEp", "Sleep", "WanderE", "WanderEp")


def rec(
    condition="1E1Ep",
    model="NA",
    seed=0,
    survived=True,
    T=1800.0,
    C=0.006,
    sleep=0.1,
    none=0.02,
    a_E=0.5,
    a_Ep=0.5,
    ref=(0.5, 0.5),
    **shares,
):
    share = {a: (1.0 - sleep - none) / 7 for a in ACTIONS if a != "Sleep"}
    share.update(Sleep=sleep, none=none, **shares)
    return {
        "condition": condition,
        "model": model,
        "seed": seed,
        "survived": survived,
        "survival_time_s": T if not survived else 1800.0,
        "ep_consumption_rate": C,
        "action_share": share,
        "final": {"a_E": a_E, "a_Ep": a_Ep, "E": 0.5, "Ep": 0.5},
        "parameters": {"selection": {"motivation": {"a_ref_E": ref[0], "a_ref_Ep": ref[1]}}},
    }


def pair(condition, n, **kw):
    """n seeds run with both models, identical."""
    return [rec(condition, m, s, **kw) for s in range(n) for m in ("NA", "A")]


def by_name(claim, words):
    (found,) = [c for c in claim["checks"] if words in c["name"]]
    return found


# ----------------------------------------------------------------------------- statistics


def test_fisher_p_of_known_tables():
    table, p = claim_stats.fisher_survival(
        [rec(survived=True)] * 3 + [rec(survived=False)], [rec(survived=True)] + [rec(survived=False)] * 3
    )
    assert table == [[3, 1], [1, 3]] and p == pytest.approx(34 / 70)  # the lady tasting tea
    _, p = claim_stats.fisher_survival([rec(survived=True)] * 4, [rec(survived=False)] * 4)
    assert p == pytest.approx(2 / 70)


def test_seed_sets():
    assert seed_set(range(50)) == "reported"
    assert seed_set(range(1000, 1050)) == "exploration"
    assert seed_set([3, 1000]) == "mixed"
    assert seed_set([60, 70]) == "other"


# ----------------------------------------------------------------------------- (a)


def test_a_passes_when_survivors_and_unsuccessful_durations_match():
    records = []
    for m in ("NA", "A"):
        records += [rec("1E1Ep", m, s) for s in range(3)] + [rec("1E1Ep", m, 3, survived=False, T=500.0)]
    a = claims.claim_a(records)
    assert a["pass"] is True
    assert by_name(a, "Fisher")["value"] == pytest.approx(1.0)
    assert by_name(a, "unsuccessful")["value"] == pytest.approx(1.0)


def test_a_fails_on_survivors_in_one_condition():
    records = pair("1E1Ep", 4)  # passes
    records += [rec("4E1Ep", "NA", s) for s in range(4)] + [
        rec("4E1Ep", "A", s, survived=False, T=100.0 + s) for s in range(4)
    ]
    a = claims.claim_a(records)
    assert a["pass"] is False and "4E1Ep" in a["note"]
    fisher = by_name(a, "4E1Ep: survivors")
    assert fisher["value"] == pytest.approx(2 / 70) and fisher["pass"] is False
    # NA has no unsuccessful run in 4E1Ep: that KS part is not testable
    assert by_name(a, "4E1Ep: survival durations")["pass"] is None


def test_a_fails_on_the_unsuccessful_runs_durations():
    records = []
    for m, t0 in (("NA", 100.0), ("A", 1000.0)):
        records += [rec("1E4Ep", m, s, survived=False, T=t0 + s) for s in range(5)] + [rec("1E4Ep", m, 9)]
    a = claims.claim_a(records)
    assert by_name(a, "Fisher")["pass"] is True
    ks = by_name(a, "unsuccessful")
    assert ks["pass"] is False and ks["value"] == pytest.approx(2 / 252)  # D = 1, n = 5 and 5: p = 2 / C(10, 5)
    assert a["pass"] is False


def test_a_with_ks_not_testable_counts_on_fisher_alone():
    records = [rec("1E1Ep", "NA", s) for s in range(5)] + [rec("1E1Ep", "A", s) for s in range(4)]
    records.append(rec("1E1Ep", "A", 4, survived=False, T=900.0))
    a = claims.claim_a(records)
    assert by_name(a, "unsuccessful")["pass"] is None
    assert a["pass"] is True and "not testable" in a["note"] and "Fisher part alone" in a["note"]
    assert claims.claim_a([rec("1E1Ep", "NA")])["pass"] is None  # no condition with both models


# ----------------------------------------------------------------------------- (b)


def _stable(n=6, **a_kw):
    records = [rec("1E1Ep", "NA", s, C=0.006 + 1e-5 * s, a_E=0.48, a_Ep=0.49) for s in range(n)]
    kw = dict(a_E=0.52, a_Ep=0.55)
    kw.update(a_kw)
    return records + [rec("1E1Ep", "A", s, C=0.006 + 1e-5 * s, **kw) for s in range(n)]


def test_b_passes_when_nothing_changes():
    b = claims.claim_b(_stable())
    assert b["pass"] is True
    assert by_name(b, "a_E under A")["value"] == pytest.approx(0.04)
    names = [c["name"] for c in b["checks"]]
    assert "none share A vs NA" in names and "Sleep share A vs NA" in names and len(names) == 2 + 2 + 9


@pytest.mark.parametrize(
    "change, failing",
    [
        (dict(a_Ep=0.61), "a_Ep under A"),  # 22 % above the reference
        (dict(sleep=0.14), "Sleep share"),  # 4 points
        (dict(none=0.06), "none share"),
    ],
)
def test_b_fails_on_availability_or_shares(change, failing):
    b = claims.claim_b(_stable(**change))
    assert b["pass"] is False and by_name(b, failing)["pass"] is False


def test_b_fails_on_consumption_and_is_not_testable_without_1e1ep():
    records = [r for r in _stable() if r["model"] == "NA"]
    records += [rec("1E1Ep", "A", s, C=0.004 + 1e-5 * s) for s in range(6)]
    b = claims.claim_b(records)
    assert b["pass"] is False and by_name(b, "C_Ep")["pass"] is False
    assert claims.claim_b(pair("4E1Ep", 3))["pass"] is None


# ----------------------------------------------------------------------------- (c)


def _economy(n=10, a_sleep=0.25):
    return [rec("4E1Ep", "NA", s, C=0.0060 + 1e-5 * s, sleep=0.10) for s in range(n)] + [
        rec("4E1Ep", "A", s, C=0.0050 + 1e-5 * s, sleep=a_sleep) for s in range(n)
    ]


def test_c_passes_with_more_sleep_and_lower_consumption():
    c = claims.claim_c(_economy())
    assert c["pass"] is True
    assert by_name(c, "Sleep")["value"] == pytest.approx(2.5)
    ks = by_name(c, "C_Ep NA vs A (all trials)")
    assert ks["value"] == pytest.approx(2 / 184756) and "D = 1.000" in ks["detail"]  # p = 2 / C(20, 10)


def test_c_fails_on_too_little_sleep():
    c = claims.claim_c(_economy(a_sleep=0.19))
    assert c["pass"] is False and by_name(c, "Sleep")["pass"] is False


def test_c_starvation_does_not_pass_for_economy():
    """A's survivors consume as NA does; its low mean C_Ep comes from early deaths only."""
    n = 20
    records = [rec("4E1Ep", "NA", s, C=0.0060 + 1e-5 * s, sleep=0.1) for s in range(n)]
    records += [rec("4E1Ep", "A", s, C=0.0060 + 5e-5 * s, sleep=0.3) for s in range(4)]
    records += [rec("4E1Ep", "A", s, survived=False, T=300.0, C=0.002 + 1e-5 * s, sleep=0.3) for s in range(4, n)]
    c = claims.claim_c(records)
    assert by_name(c, "C_Ep lower under A (all trials)")["pass"] is True
    assert by_name(c, "C_Ep NA vs A (all trials)")["pass"] is True
    assert by_name(c, "C_Ep NA vs A (survivors only)")["pass"] is False
    assert c["pass"] is False


def test_c_not_testable():
    assert claims.claim_c(pair("1E1Ep", 3))["pass"] is None
    records = [r for r in _economy() if r["model"] == "NA"]
    records += [rec("4E1Ep", "A", s, survived=False, T=100.0, C=0.004 + 1e-5 * s, sleep=0.3) for s in range(10)]
    c = claims.claim_c(records)  # no survivor under A: the survivors-only part cannot pass
    assert by_name(c, "C_Ep NA vs A (survivors only)")["pass"] is None and c["pass"] is None


# ----------------------------------------------------------------------------- (d)


def test_d_passes_when_sleep_barely_changes_and_consumption_does_not():
    records = _economy()  # 4E1Ep Sleep +15 points
    records += [
        rec("1E4Ep", m, s, C=0.0057 + 1e-5 * s, sleep=0.28 if m == "NA" else 0.30)
        for s in range(10)
        for m in ("NA", "A")
    ]
    d = claims.claim_d(records)
    assert d["pass"] is True
    assert by_name(d, "Sleep change")["value"] == pytest.approx(0.02 - 0.15)
    assert by_name(d, "C_Ep")["value"] == pytest.approx(1.0)


def test_d_fails_on_consumption_and_is_not_testable_without_4e1ep():
    records = [rec("1E4Ep", "NA", s, C=0.0060 + 1e-5 * s, sleep=0.28) for s in range(10)]
    records += [rec("1E4Ep", "A", s, C=0.0050 + 1e-5 * s, sleep=0.29) for s in range(10)]
    d = claims.claim_d(records + _economy())
    assert d["pass"] is False and by_name(d, "C_Ep")["pass"] is False
    alone = claims.claim_d(records)
    assert by_name(alone, "Sleep change")["pass"] is None and alone["pass"] is False  # C_Ep still fails
    same_c = [dict(r, ep_consumption_rate=0.0057) for r in records]
    assert claims.claim_d(same_c)["pass"] is None  # C_Ep passes, Sleep needs 4E1Ep
    assert claims.claim_d(_economy())["pass"] is None  # no 1E4Ep


def test_d_fails_when_sleep_changes_as_much_as_in_4e1ep():
    records = _economy()
    records += [rec("1E4Ep", m, s, sleep=0.1 if m == "NA" else 0.3) for s in range(10) for m in ("NA", "A")]
    d = claims.claim_d(records)
    assert by_name(d, "Sleep change")["pass"] is False and d["pass"] is False


# ----------------------------------------------------------------------------- (e)


def _maps(e=(0.15, 0.12, 0.08, 0.33), split=None):
    out = {}
    for label, share in zip(("rho0", "1E1Ep", "4E1Ep", "1E4Ep"), e):
        out[label] = {"exposure": label, "share_E": share, "share_Ep": 1 - share, "share_none": 0.0}
        if split is not None:
            out[label]["split_share"] = split
            out[label]["mirror"] = {"share_E": share}
    return out


def test_e_passes_when_mirrored_maps_shift_towards_the_less_abundant_resource():
    e = claim_e(_maps(split=0.05))
    assert e["pass"] is True
    assert by_name(e, "after 4E1Ep")["value"] == pytest.approx(-0.04)
    assert by_name(e, "map 1E4Ep")["value"] == pytest.approx(0.05)
    assert "mirrored map 33.0%" in by_name(e, "map 1E4Ep")["detail"]


def test_e_fails_unmirrored_even_when_the_directions_hold():
    e = claim_e(_maps())
    assert e["pass"] is False and "maps not mirrored" in e["note"] and "directions hold" in e["note"]
    assert by_name(e, "after 1E4Ep")["pass"] is True


@pytest.mark.parametrize(
    "maps, failing",
    [
        (_maps(e=(0.15, 0.12, 0.20, 0.33), split=0.05), "after 4E1Ep"),  # wrong direction
        (_maps(split=0.2), "map 1E1Ep"),  # the choice does not survive mirroring
    ],
)
def test_e_fails_on_direction_or_split(maps, failing):
    e = claim_e(maps)
    assert e["pass"] is False and by_name(e, failing)["pass"] is False


def test_e_not_testable_without_the_maps():
    maps = _maps(split=0.05)
    del maps["1E4Ep"]
    e = claim_e(maps)
    assert e["pass"] is None and "1E4Ep" in e["note"]
    assert claim_e({})["pass"] is None


# ----------------------------------------------------------------------------- the card


def test_scorecard_effect_sizes_and_rendering():
    records = _economy() + [rec("1E4Ep", m, s, C=0.0057, sleep=0.3) for s in range(10) for m in ("NA", "A")]
    card = scorecard(
        records,
        _maps(),
        {"selector": "cbg", "duration_s": 1800.0, "seeds": list(range(1000, 1010)), "version": "0.2.0"},
    )
    assert [c["id"] for c in card["claims"]] == ["a", "b", "c", "d", "e"]
    assert card["claims"][1]["pass"] is None  # no 1E1Ep
    fx = card["effect_sizes"]
    assert fx["sleep_ratio_4E1Ep"]["ours"] == pytest.approx(2.5)
    assert fx["sleep_ratio_4E1Ep"]["paper"] == pytest.approx(0.5 / 0.174)
    assert fx["c_ep_relative_fall_4E1Ep"]["paper"] == pytest.approx(1 / 6)
    assert fx["ks_d_c_ep_4E1Ep"]["ours"] == pytest.approx(1.0) and fx["ks_d_c_ep_1E4Ep"]["ours"] == 0.0
    assert card["settings"]["seed_set"] == "exploration"
    json.loads(scorecard_render.render_json(card))
    md = scorecard_render.render_markdown(card)
    assert "EXPLORATION seeds" in md and "NOT TESTABLE" in md and "## (e) FAIL" in md
    b_md = scorecard_render.render_markdown(scorecard(_stable()))
    for text in (md, b_md):  # a | inside a cell is escaped: every row of a table has its header's columns
        rows = [line for line in text.splitlines() if line.startswith("|")]
        cells = [len(re.findall(r"(?<!\\)\|", line)) for line in rows]
        assert rows and all(n in (4, 7) for n in cells), [r for r, n in zip(rows, cells) if n not in (4, 7)]
    assert "\\|share A - share NA\\|" in b_md


def test_claims_imports_no_simulator():
    code = (
        "import sys, scenarios.analysis.scorecard, scenarios.analysis.scorecard_render; bad = [m for m in ('pybullet', 'cv2', 'numba', 'scenarios.cycle.trial', "
        "'scenarios.procedures.sweep', 'robot') if m in sys.modules]; assert not bad, bad"
    )
    res = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr


def test_the_report_writes_the_scorecard(tmp_path):
    from scenarios.analysis import report
    from scenarios.procedures.sweep import sweep

    sweep(tmp_path, conditions=["1E1Ep"], environments=2, duration=10.0, workers=1, progress=False)
    printed = []
    paths = report.build_report(tmp_path, echo=printed.append)
    assert tmp_path / "claims.json" in paths and tmp_path / "claims.md" in paths
    card = json.loads((tmp_path / "claims.json").read_text())
    assert [c["id"] for c in card["claims"]] == ["a", "b", "c", "d", "e"]
    for c in card["claims"]:
        assert set(c) >= {"id", "claim", "checks", "pass", "note"}
        for k in c["checks"]:
            assert set(k) >= {"name", "statistic", "value", "threshold", "pass"}
    verdicts = {c["id"]: c["pass"] for c in card["claims"]}
    assert verdicts["a"] is not None and verdicts["b"] is not None
    assert verdicts["c"] is verdicts["d"] is verdicts["e"] is None  # 4E1Ep, 1E4Ep and the maps not run
    assert card["settings"] == {
        **card["settings"],
        "selector": "cbg",
        "duration_s": 10.0,
        "seeds": [0, 1],
        "seed_set": "reported",
        "trials": 4,
    }
    md = (tmp_path / "claims.md").read_text()
    assert "REPORTED seeds" in md and all(f"## ({i})" in md for i in "abcde")
    assert printed and "| (a) |" in printed[0]
