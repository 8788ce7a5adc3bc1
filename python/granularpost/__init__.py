"""granularpost: the suite's python package (post-processing and case tools).

Generic core: caseio (readers/writers of dumps, fields, caseParameters),
foamio (the checkers' light field readers), parameters (caseParameters
schemas), runrecord (what a run was made with; fresh, resume, complete),
casecopy (a case's source files only, a thin case on its template),
pipecase (the conveying family's parametrised pipe), metrics (each run's
metrics.json), series (ParaView's particle .series files on the fluid's
clock), stats (steady state, standard errors), csvio (tables: the units
line, one name per quantity), plots, synthetic (synthetic fields for
tests), restitution (restitution <-> damping), references (the validation
targets), sweeprun and
tradestudy (sweeps and trade studies). Scene families: profiles, regime,
pipeline, headline and continuity (conveying pipes; continuity: the
bound on Q*), fluidizedbed (liquid beds), vibratedbed (the vibrated
liquid-fluidized bed, SPEC 7 F), attrition (the bulk-attrition diffusion
model, SPEC eqs. (15)-(17), and its fit to W'(t)).
Put on PYTHONPATH by etc/bashrc. See tutorials/tools/README.md."""

__all__ = ["attrition", "casecopy", "caseio", "continuity", "csvio", "fluidizedbed", "foamio", "headline", "metrics",
           "parameters", "pipecase", "pipeline", "plots", "profiles", "references", "regime",
           "restitution", "runrecord", "series", "stats", "sweeprun", "synthetic",
           "tradestudy", "vibratedbed", "vibratedcase", "electrostatics", "radial", "bend"]
