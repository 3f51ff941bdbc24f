#!/bin/sh
# Coarse-grid replay of the turn-90 plan in replays/turn-90/plan (fused RANS tables; docs/replay.md,
# "The five replays").  Run from the repository root; rerunning the same command continues from
# the checkpoint replays/turn-90/coarse/replay.npz (written every 5 steps).
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 exec nice -n 5 python3 -m saccon_fdm.cli.main replay turn-90 \
  --plan replays/turn-90/plan --tables saccon_fdm/data/tables/sle_fused --level coarse --span auto \
  --inner-iterations 10 --checkpoint-every 5 \
  --keep-checkpoint-at 1.77 --keep-checkpoint-at 5.6 --no-plots \
  --out replays/turn-90/coarse "$@"
