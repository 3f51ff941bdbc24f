#!/bin/sh
# Coarse-grid replay of the lazy-eight-fast plan in replays/lazy-eight-fast/plan (fused RANS tables; docs/replay.md,
# "The five replays").  Run from the repository root; rerunning the same command continues from
# the checkpoint replays/lazy-eight-fast/coarse/replay.npz (written every 5 steps).
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 exec nice -n 5 python3 -m saccon_fdm.cli.main replay lazy-eight-fast \
  --plan replays/lazy-eight-fast/plan --tables saccon_fdm/data/tables/sle_fused --level coarse --span auto \
  --inner-iterations 10 --checkpoint-every 5 --no-plots \
  --out replays/lazy-eight-fast/coarse "$@"
