#!/bin/sh
# Coarse-grid replay of the pull-up plan in replays/pull-up/plan (fused RANS tables; docs/replay.md,
# "The five replays").  Run from the repository root; rerunning the same command continues from
# the checkpoint replays/pull-up/coarse/replay.npz (written every 5 steps).
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 exec nice -n 5 python3 -m saccon_fdm.cli.main replay pull-up \
  --plan replays/pull-up/plan --tables saccon_fdm/data/tables/sle_fused --level coarse --span auto \
  --inner-iterations 10 --checkpoint-every 5 --no-plots \
  --out replays/pull-up/coarse "$@"
