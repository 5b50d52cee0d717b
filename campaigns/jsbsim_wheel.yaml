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
name: jsbsim_wheel
title: "The jsbsim wheel's aircraft through pss import-jsbsim"
import_table:
  aircraft: wheel
  timeout_s: 60
