"""The damped variants of the paper's claims (the scenes' dissipation key): their report."""
