#!/usr/bin/env bash
# Issue 20, everything after the fit's 80 evaluations, in the order results/fit/PLAN.md gives.
#
#     bash results/fit/finish.sh          # from the project's root, with '.[fit]' installed
#
# Every step resumes where it stopped (fingerprinted sweeps through the runner), so after an
# interruption the same command goes on. The one step that is a judgement, not a command, is
# left out: whether the validation meets PLAN.md's criterion, which makes the fitted setting
# the default (then the version is bumped and the folders of item 6 are rerun) or leaves it a
# preset only.
set -euo pipefail
cd "$(dirname "$0")/../.."
PLAN=results/fit/PLAN.yaml
OUT=results/fit
WORKERS=${WORKERS:-2}

step() { echo "== $(date -u +%FT%TZ) $*"; "$@"; }

# the budget's last evaluations (nothing to do once it is spent), then fit.csv, best.json, best.yaml
step python -m scenarios.fit "$PLAN" --out "$OUT" --workers "$WORKERS" --quiet
# the best setting on the validation seeds 3100-3149 (NA), judged by the plan's rule
step python -m scenarios.fit_check "$PLAN" --out "$OUT" --stage validate --workers "$WORKERS"
step python -m scenarios.fit_check "$PLAN" --out "$OUT" --stage reach
# the best setting's own reference availabilities, measured on it (PLAN.md, amendment 1)
step python -m scenarios.fit_check "$PLAN" --out "$OUT" --stage reference --workers "$WORKERS"
# the shipped preset, written from the study and that reference (refused before the budget is spent)
step python -m scenarios.fit_check "$PLAN" --out "$OUT" --stage preset
# the test: Table 1 on the reported seeds 0-49, NA and A, with the choice maps
step python -m scenarios.experiment --parameters coninx2011-fit --conditions 1E1Ep 4E1Ep 1E4Ep \
    --environments 50 --out results/table1-fit --choice --workers "$WORKERS" --quiet
# its NA column judged by the plan's rule on those seeds (C_Ep's bound too: the issue's test)
step python -m scenarios.fit_check "$PLAN" --out "$OUT" --stage reported --table results/table1-fit
# how much the answer depends on the fit: knife edges, the ten best settings' A columns, figures
step python -m scenarios.fit_check "$PLAN" --out "$OUT" --stage robustness --workers "$WORKERS"
step python -m scenarios.fit_check "$PLAN" --out "$OUT" --stage ten-best --workers "$WORKERS"
step python -m scenarios.fit_check "$PLAN" --out "$OUT" --stage figures
echo "== $(date -u +%FT%TZ) done"
