# Default study: the full reproduction, sized for a 2-core laptop.
results_dir: results
kinematics:
  # Body length (m), wave frequency (Hz), tanh ramp of Eq. 55 (alpha is then
  # averaged over one period after 5 periods).
  L: 1.0
  f: 1.0
  ramp: true
  alpha:              # quadrature of alpha and the self-contact test used by the optimiser
    n_s: 128          # even number of arclength intervals (cumulative Simpson)
    n_t: 32           # time samples per period
    n_body: null      # null: continuum body mean; N: mean over N link midpoints
    t0_periods: null  # null: 5 with the ramp, 0 without
    gap: 0.15         # parts farther apart than gap*L in s are "non-adjacent"
    clearance: 0.08   # they must stay clearance*L apart (twice the eel's half-width)
    n_contact: 64     # backbone intervals of the contact test (divides n_s)
    mass: uniform     # mass of the com/momentum-free frames: uniform, ibamr2d, ibamr3d, kk2d, kk3d
  optimise:
    frame: head       # frame of the objective (head, com, momentum-free)
    method: SLSQP
    maxiter: 200
    ftol: 1.0e-10
    seed: 20130611
    de_maxiter: 60
    de_popsize: 10
    de_tol: 1.0e-6
    n_starts: 16
    max_population_starts: 10
    cluster_tol: 0.02
  alpha_table:
    n_s: 512
    n_t: 64
    n_chain: 40       # also report the mean over the 40 links of the chain model
  gaits:
    frames: [head, momentum-free]
    n_lines: 8
    vtk_frame: momentum-free
    vtk_n_s: 101
    vtk_n_t: 61
    vtk_periods: 3.0
  extra_gaits: {}     # name: [K0, K1, K2, K3, tau_tail]
ib_solver:
  # Overrides (nested keys of ib_solver.config, or dotted names) applied on top of
  # each shipped case (ib_solver.cases): `common` to every case, `eel` to the
  # eel2d runs, `cases.<name>` to one case.  Sized for 2 cores: each run minutes.
  common: {}
  eel: {resolution: 64, time: {t_end: 6.0}}
  cases:
    cylinder-re20: {resolution: 16}
    cylinder-re40: {resolution: 16}
    cylinder-re100: {resolution: 12}
    cylinder-re200: {resolution: 12}
    oscillating-cylinder: {resolution: 16}
    sphere-re100: {resolution: 8}
