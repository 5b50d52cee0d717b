# The import table of the whole jsbsim wheel (pss.campaign.import_table): `pss import-jsbsim` tried on
# every aircraft JSBSim ships, as a new user would, each in its own process at a cruise-like condition
# of its class (pss.campaign.import_table.CONDITIONS: airliner cruise, fighter subsonic cruise, light
# aircraft; gliders and lifting bodies in the unpowered glide), killed after timeout_s (hung); the
# shipped-adapter aircraft (f16, f104, F4N, f15) also through the generic adapter. One row per attempt:
# aircraft, condition, outcome (imported / imported, checks failed / refused / internal error / hung),
# reason, checks, import_s, wall_s, exit.
# Run: pss run campaigns/jsbsim_wheel.yaml --out DIR   (about 10 min on 2 cores; resumable: a finished
# row is reused on a rerun until the pss code or the jsbsim version changes). Writes
# DIR/tables/import_table.{csv,parquet}, the imports under DIR/import_table/, a table in DIR/index.html.
# Measured 2026-12-22 (jsbsim 1.3 wheel, 2 shared cores, nice): 112 s wall from scratch, 2.8 s rerun (64 rows
# reused). 64 attempts (60 aircraft + 4 generic): 29 imported, 5 imported after the --throttle 1 advice,
# 3 + 2 imported with checks failed (Camel, dr1, f16 generic; DHC6, pc7 after the advice), 23 + 2 refused
# (rigid-body triangle inequality of the shipped inertias: 787-8, A4, Concorde, L410, MD11, c310, f22,
# global5000; no aileron or rudder read, missing axes, no trim); no internal error, none hung; 30 distinct
# aircraft imported without a hand-written adapter with every check passing. Row for row (condition,
# outcome, reason, checks, exit) the same as benchmarks/import_wheel.py of main before the move.
name: jsbsim_wheel
title: "The jsbsim wheel's aircraft through pss import-jsbsim"
import_table:
  aircraft: wheel
  timeout_s: 60
