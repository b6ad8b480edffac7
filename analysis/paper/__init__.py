"""The paper's side: its claims as data, the drop-height and dissipation calibrations, the
claims at half their timesteps, and the figures across the paper's scenes."""
