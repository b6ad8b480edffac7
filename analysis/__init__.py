"""Granular containers: scenes, chain model, reference integrator, LAMMPS engine, analysis."""


def __getattr__(name: str):
    # analysis.__version__, read when asked for: importing the package stays free of it.
    if name == "__version__":
        from analysis.provenance import package_version
        return package_version()
    raise AttributeError(f"module 'analysis' has no attribute {name!r}")
