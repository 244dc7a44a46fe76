"""comparison: the reduced chain-link model against immersed-body CFD for the same gaits (issue 5).

Modules
-------
config       the validated ``comparison`` config section (frozen dataclasses)
reduced      the chain-link body matched to the IBAMR eel, run with a gait's curvature law
resolved     2D (and coarse 3D) eel runs through :func:`ib_solver.run.simulation.run_case`;
             COM velocities and period means
wake         enstrophy and circulation of shed vortices of a 2D vorticity field
ranking      ranks, Kendall's tau, discordant pairs
convergence  observed order, Richardson extrapolation, GCI of a resolution study
tables       the per-gait, per-resolution, wake and ranking tables (pure functions)
plots        Figs. 10 and 11 (2D) and the convergence figure
io           every file read and written by the package
pipeline     the entry points of the Snakemake rules (compare, fig10, fig11, ...)
"""
