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
reduced_model:
  # Analyses (Figs. 4-9, 12; reduced_model.{passive,modal,sweeps}).  Each block may
  # omit keys (the code's defaults); unknown keys are errors.  Chain-model targets
  # (Figs. 2-3, Table 3) have their own sub-keys.
  # Chain-model targets (reduced_model.targets): Figs. 2-3, Table 3.
  fig2: {N: 40, amplitudes: [0.025, 0.035], periods: 8, samples_per_period: 100, rtol: 1.0e-6, vtk_every: 2}
  fig3: {N: 40, B: 0.00123, periods: 5, samples_per_period: 100, rtol: 1.0e-6, vtk_every: 2}
  table3: {N: 40, B: 0.025, E: [5.0e+3, 7.0e+3, 2.0e+4, 4.0e+4, 9.0e+4, 2.0e+5], periods: 20, samples_per_period: 200, rtol: 1.0e-6}
  fig4: {L: 0.2, radius: 0.01, F0: 0.01, tau0: 1.0e-5, Omega: 1.0, n_theta: 13, periods: 160, samples_per_period: 32}
  fig5: {L: 0.2, radius: 0.01, A_f: 0.1, f: 0.15915494309189535, wavelength_over_L: 10.0, periods: 160, samples_per_period: 64}
  fig6: {preset: table1, N: 40, lighthill_length: body, A_f: 0.1, f: 0.15915494309189535, wavelength_over_L: 0.5, periods: 10, samples_per_period: 64, rtol: 1.0e-6, n_snapshots: 8}
  fig7: {preset: table2, N: 40, n_shapes: 3, n_weights: 15}
  fig8: {preset: table1, N: 40, periods: 6, samples_per_period: 50, rtol: 1.0e-6, n_modes: 8}
  fig9: {preset: table1, N: 40, B: 0.025, freqs: [1, 2, 4, 6, 8, 10, 12, 15, 20, 25, 30, 35, 40, 50, 60], periods: 6, max_periods: 40, tol: 1.0e-3, samples_per_period: 50, rtol: 1.0e-6, workers: 1, n_insets: 4}
  fig12: {preset: table1, N: 40, B: 0.025, E_min: 1000.0, E_max: 1.0e+7, n_E: 11, periods: 6, max_periods: 30, tol: 1.0e-3, samples_per_period: 50, rtol: 1.0e-6, workers: 1, n_harmonics: 5}
ib_solver:
  # Overrides (nested keys of ib_solver.run.config, or dotted names) applied on top of
  # each shipped case (ib_solver.run.cases): `common` to every case, `eel` to the
  # eel2d runs, `cases.<name>` to one case.  Sized for 2 cores: each run minutes.
  common: {fluid: {workers: 1}}   # FFT threads per run: --cores 2 runs two jobs at once
  eel: {resolution: 64, time: {t_end: 10.0}}   # steady swimming within ~2% by t = 10/f
  cases:
    cylinder-re20: {resolution: 16}
    cylinder-re40: {resolution: 16}
    cylinder-re100: {resolution: 12}
    cylinder-re200: {resolution: 12}
    channel-cylinder-re20: {resolution: 100}   # D/10; multiples of 100 only (D/20 ~25 CPU-min)
    oscillating-cylinder: {resolution: 16}
    sphere-re100: {resolution: 8}
comparison:
  # Reduced chain-link model vs resolved 2D eel for the same gaits (Figs. 10-11).
  # Sized for 2 cores: 4 gaits x 3 resolutions of the 2D eel (~60 CPU-min).
  # 32 cells per L is too coarse (half-width 1.3 cells: U/(Lf) 0.18 vs 0.45 at 64).
  gaits: null            # null: G0, G1, G2, Gglobal and kinematics.extra_gaits
  rank_frame: head       # frame of the alpha that is ranked (the optimiser's)
  resolved:
    resolutions: [64, 96, 128]   # cells per L; the finest is compared
    t_end: 10.0                  # s (10 periods: steady swimming within ~2%)
    snapshot_time: 5.0           # the paper's t = 5/f
    field_interval: 1.0          # s between field frames (divides snapshot_time)
    tolerance: 0.05              # on the finest grid's relative error of U: from the last two changes (< 4 grids) or the least-squares uncertainty (>= 4 grids) (comparison.convergence)
    overrides: {}
    # lab: the eel2d cases (periodic 8L x 4L, the paper's domain); frame: eel2d-frame
    # (periodic 5L x 2L that follows the eel: 1/4 of the cells, 1-2 % slower than lab for
    # G0-G2; not for Gglobal, 7 % apart at 192 cells per L -- see VALIDATION.md)
    box: lab
    # grid sequencing (config/paper.yaml): null, or a resolution below the finest whose
    # state at sequence_time (s) every finer run starts from; Figs. 10-11 then use it
    sequence_from: null
    sequence_time: 7.0
    checkpoint_interval: 0.5     # s between checkpoints; a stopped job resumes from its folder's checkpoint.h5 (0 = none)
    settle_tol: 0.01             # periodic swimming: last two full periods' speeds within 1 %; converged needs every run settled
  # The 3D self-propelled eel (Figs. 10-11 in 3D: rules fig10_3d, fig11_3d; tables
  # convergence_3d.csv, convergence_study_3d.csv, ranking_3d.csv). One run per gait and rung;
  # a rung is the finest cells per L, the coarsest level staying L/4 (comparison.config.RUNGS_3D):
  #   8: levels 2, ratios [2]   16: 2, [4]   32: 3, [4, 2]   64: 3, [4, 4]   128: 4, [4, 4, 2]
  # with |omega| > 2f refined on every level but the finest (128 is the paper's hierarchy).
  # Here only G0 on L/32 to t = 6/f: ~26 000 cells, ~930 steps, ~2-3 CPU-min measured on this
  # machine (the 2D study above is ~60). L/64 is ~45 CPU-min a gait to 8/f and L/128 ~15 h:
  # config/paper3d.yaml, for a cluster.
  resolved_3d:
    enabled: true
    gaits: [G0]                  # named gaits or kinematics.extra_gaits
    resolutions: [32]            # rungs (above), ascending; the finest gives the figures
    adaptive: true               # false: the uniform eel3d (32 N^3 cells; smoke checks only)
    t_end: 6.0                   # s
    field_interval: 1.0          # s between field and body-point frames (divides snapshot_time)
    snapshot_time: 5.0           # Fig. 11 in 3D at the paper's t = 5/f
    checkpoint_interval: 0.25    # s between checkpoints; a stopped job resumes from its checkpoint.h5
    threshold: 4.0               # Fig. 11 isosurface |omega|/f (the paper's 4)
    spacing: null                # m, of the box Fig. 11 resamples onto; null: the finest level's
    overrides: {}                # further ib_solver overrides of every 3D run
  # The chain (Taylor drag) takes tens of periods to reach its speed: it runs on
  # past `periods`, 4 at a time, until the per-period speed changes < tol (relative).
  reduced: {model: pm, N: 40, EJ: 10.0, damping_time: 0.01, K: 1.0e+5, drag: taylor,
            C_N: 1.0, min_radius: 0.004, periods: 10, max_periods: 120, tol: 1.0e-3,
            samples_per_period: 50, rtol: 1.0e-6, max_kappa_error: 0.2,
            periodic: true}   # U_mean from the chain's periodic orbit (the march: its fallback)
  wake: {threshold: 4.0, min_cells: 4, exclusion: 0.05}
ranking:
  # The gait-ranking study (issue 27; comparison.ranking_study): G0, G1, G2, Gglobal, the local
  # maxima Gmax<k> of the global search, kinematics.extra_gaits and n_sample Sobol gaits S<i>,
  # each run resolved (eel2d-amr) and scored by the cheap predictors.  37 resolved runs at 64
  # cells per L are hours on 2 cores, so the default run leaves it out (enabled: false);
  # config/ranking.yaml is the full study (`snakemake --cores 2 ranking_study
  # --configfile config/ranking.yaml`).
  enabled: false
  n_sample: 32                 # Sobol gaits (scrambled, seed below; self-contacting ones rejected)
  seed: 20261221
  local_maxima: [3]            # 1-based indices into optimise.json global.local_maxima (1 = Gglobal, 2 = G2 here)
  gaits: null                  # null: all of the above; or a subset of their names
  resolution: 64               # cells per L of every gait (eel2d-amr: levels 3, ratios [4, 4], |omega| > 0.5, 1)
  fine_resolution: 128         # the grid-to-grid check (levels 4, ratios [4, 4, 2], |omega| > 0.5, 1, 2)
  fine_gaits: []               # its gaits (>= 8 spanning the speeds: config/ranking.yaml)
  t_end: 12.0                  # s (12 periods)
  checkpoint_interval: 0.5     # s; a stopped run resumes from its checkpoint (--restart)
  settle_tol: 0.01             # periodic: the last two periods' speeds within 1 %
  # An unsettled run goes on from its end state, extend_periods periods at a time, until it
  # settles or reaches max_t_end (s); null: t_end, no extension (config/ranking.yaml: 40)
  extend_periods: 4
  max_t_end: null
  bootstrap: 2000              # resamples of the 95 % intervals of tau and rho
  bootstrap_seed: 20261222
  confidence: 0.95
  alpha_mass: ibamr2d          # mass of alpha's com and momentum-free frames (the 2D eel)
  strouhal: 0.3                # St* of U_strouhal = 2 A f / St*
  chain_variants: [taylor, lighthill, taylor2d]
  chain: {periodic: false}     # comparison.reduced overrides of the study's chains (the march: ~3-4 CPU-s each)
  elongated_body: {n_s: 256, n_t: 64, t0_periods: 5.0, mass: ibamr2d, tail_mass: null, C_N: 1.0, min_radius: 0.004}
  fit_features: [alpha_mf, tail_amplitude, U_ebt]   # fit_loo: least squares on these, leave-one-out
