"""From trajectories to numbers: observables (the signals table), metrics on signals, and
the comparison of two engines."""
