#!/bin/sh
# The Table 5.4 point at alpha0 0 deg, 3 Hz (k 0.0442), M 0.3, Re 1.93e6, 5 deg about the MRP,
# 32 steps per period, 3 periods; rerunning this command from the repository root continues
# from results/unsteady/pitch_a0_3hz/oscillation.npz.
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 exec nice -n 5 python3 -m saccon_fdm.cli.main cfd oscillate \
  --mode pitch --alpha0 0 --amplitude 5 --frequency 3 --mach 0.3 --reynolds 1.93e6 \
  --steps-per-period 32 --periods 3 --inner-iterations 10 --inner-residual-drop 1e-3 \
  --inner-force-tolerance 1e-5 --inner-refactor-every 0 --checkpoint-every 2 \
  --out results/unsteady/pitch_a0_3hz
