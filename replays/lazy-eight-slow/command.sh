#!/bin/sh
# Coarse-grid replay of the lazy-eight-slow plan in replays/lazy-eight-slow/plan (fused RANS tables; docs/replay.md,
# "The five replays").  Run from the repository root; rerunning the same command continues from
# the checkpoint replays/lazy-eight-slow/coarse/replay.npz (written every 5 steps).
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 exec nice -n 5 python3 -m saccon_fdm.cli.main replay lazy-eight-slow \
  --plan replays/lazy-eight-slow/plan --tables saccon_fdm/data/tables/sle_fused --level coarse --span auto \
  --inner-iterations 10 --checkpoint-every 5 --no-plots \
  --out replays/lazy-eight-slow/coarse "$@"
