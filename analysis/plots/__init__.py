"""Figures of one run or one scene in the project's two-engine style, which the paper's and
the studies' figures build on."""
