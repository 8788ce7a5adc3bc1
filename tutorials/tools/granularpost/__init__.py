"""granularpost: post-processing of the CFD-DEM conveying tutorials.

Modules: caseio (readers/writers), stats (steady state, standard errors),
profiles (concentration, flow rate, pressure), regime (metrics and
classifier), plots (figures and tables), pipeline (per-case steps),
sweeprun (parameter sweeps), synthetic (synthetic fields for tests).
See tutorials/tools/README.md."""

__all__ = ["caseio", "stats", "profiles", "regime", "plots", "pipeline", "sweeprun",
           "synthetic"]
