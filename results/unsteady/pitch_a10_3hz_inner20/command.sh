#!/bin/sh
# Independence study of the Table 5.4 point at alpha0 10 deg, 3 Hz: the inner cap doubled (20), the reference's steps per period.
# Branched from the end of period 3 (step 96) of results/unsteady/pitch_a10_3hz, one more period
# (--periods counts from the parent's start); rerunning this command from the repository root
# continues from results/unsteady/pitch_a10_3hz_inner20/oscillation.npz.
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 exec nice -n 5 python3 -m saccon_fdm.cli.main cfd oscillate \
  --mode pitch --alpha0 10 --amplitude 5 --frequency 3 --mach 0.3 --reynolds 1.93e6 \
  --steps-per-period 32 --periods 4 --inner-iterations 20 --inner-residual-drop 1e-3 \
  --inner-force-tolerance 1e-5 --inner-force-after-drop 0.5 --inner-refactor-every 0 --checkpoint-every 2 \
  --cg 0.55 --branch-from results/unsteady/pitch_a10_3hz --out results/unsteady/pitch_a10_3hz_inner20
