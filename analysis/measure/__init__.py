"""From trajectories to numbers: observables (the signals table), metrics on signals, the
comparison of two engines, the health of a run, and runs as what the paper's side measures."""
