"""comparison: the reduced chain-link model against immersed-body CFD for the same gaits (issue 5).

Modules
-------
config       the validated ``comparison`` config section (frozen dataclasses)
reduced      the chain-link body matched to the IBAMR eel, run with a gait's curvature law
resolved     2D and 3D eel runs through :func:`ib_solver.run.simulation.run_case`;
             COM velocities, period means, run keys and cost estimates
wake         enstrophy and circulation of shed vortices of a 2D vorticity field
ranking      ranks, Kendall's tau, discordant pairs
convergence  observed order, Richardson extrapolation, GCI of a resolution study
tables       the per-gait, per-resolution (2D and 3D), wake and ranking tables (pure functions)
resample     a patch hierarchy's composite field on a uniform box (Fig. 11 in 3D)
render3d     off-screen PyVista rendering of the 3D isosurfaces, with a safe capability probe
plots        Figs. 10 and 11 (2D and 3D) and the convergence figure
io           every file read and written by the package
pipeline     the entry points of the Snakemake rules (compare, fig10, fig11, fig10_3d, ...)
"""
