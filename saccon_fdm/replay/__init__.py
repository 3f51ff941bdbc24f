"""Replay of planned manoeuvres through the time-accurate RANS solver and the load comparison of thesis Ch. 6."""
