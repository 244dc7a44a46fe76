$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Configuration of the undulate reproduction. Every section belongs to one
  package; unknown keys are errors so that a typo cannot pass silently.
type: object
additionalProperties: false
required: [results_dir, kinematics]
properties:
  results_dir:
    type: string
    description: Folder (relative to the working directory) that receives every output.
  kinematics:
    type: object
    additionalProperties: false
    description: Kinematics of the Kern & Koumoutsakos eel (Eq. 55), alpha and its optimisation.
    properties:
      L: {type: number, exclusiveMinimum: 0, description: body length (m)}
      f: {type: number, exclusiveMinimum: 0, description: wave frequency (Hz)}
      ramp: {type: boolean, description: tanh(pi f t) ramp of Eq. 55}
      alpha:
        type: object
        additionalProperties: false
        properties:
          n_s: {type: integer, minimum: 8, multipleOf: 2}
          n_t: {type: integer, minimum: 4}
          n_body: {type: ["integer", "null"], minimum: 2}
          t0_periods: {type: ["number", "null"], minimum: 0}
          gap: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          clearance: {type: number, minimum: 0}
          n_contact: {type: integer, minimum: 4, multipleOf: 2}
          mass: {enum: [uniform, ibamr2d, ibamr3d, kk2d, kk3d]}
      optimise:
        type: object
        additionalProperties: false
        properties:
          frame: {enum: [head, com, momentum-free]}
          method: {enum: [SLSQP, trust-constr]}
          maxiter: {type: integer, minimum: 1}
          ftol: {type: number, exclusiveMinimum: 0}
          seed: {type: integer, minimum: 0}
          de_maxiter: {type: integer, minimum: 1}
          de_popsize: {type: integer, minimum: 5}
          de_tol: {type: number, exclusiveMinimum: 0}
          n_starts: {type: integer, minimum: 0}
          max_population_starts: {type: integer, minimum: 0}
          cluster_tol: {type: number, exclusiveMinimum: 0}
      alpha_table:
        type: object
        additionalProperties: false
        properties:
          n_s: {type: integer, minimum: 8, multipleOf: 2}
          n_t: {type: integer, minimum: 4}
          n_chain: {type: integer, minimum: 2}
      gaits:
        type: object
        additionalProperties: false
        properties:
          frames:
            type: array
            minItems: 1
            items: {enum: [head, com, momentum-free]}
          n_lines: {type: integer, minimum: 1, maximum: 64}
          vtk_frame: {enum: [head, com, momentum-free]}
          vtk_n_s: {type: integer, minimum: 3}
          vtk_n_t: {type: integer, minimum: 2}
          vtk_periods: {type: number, exclusiveMinimum: 0}
      extra_gaits:
        type: object
        description: "name: [K0, K1, K2, K3, tau_tail] (K in 1/L, in [0, 2 pi]; tau_tail in [1.4, 1.73])"
        additionalProperties:
          type: array
          minItems: 5
          maxItems: 5
          items: {type: number}
  reduced_model:
    type: object
    additionalProperties: false
    properties:
      fig2:
        type: object
        description: 'Fig. 2: Table 1 body, Taylor drag, PM vs constrained, per travelling-wave amplitude B (m).'
        additionalProperties: false
        properties:
          N: {type: integer, minimum: 2}
          amplitudes: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
          periods: {type: number, minimum: 2}
          samples_per_period: {type: integer, minimum: 4}
          rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.1}
          vtk_every: {type: integer, minimum: 1}
          steady: {type: boolean, description: "also solve the PM steady speed as a periodic orbit"}
      fig3:
        type: object
        description: 'Fig. 3: Table 2 body, Lighthill drag, constrained / PM / leading-order; B in m.'
        additionalProperties: false
        properties:
          N: {type: integer, minimum: 2}
          B: {type: number, exclusiveMinimum: 0}
          periods: {type: number, minimum: 2}
          samples_per_period: {type: integer, minimum: 4}
          rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.1}
          vtk_every: {type: integer, minimum: 1}
      table3:
        type: object
        description: "Table 3: PM power budget (W) for each Young's modulus E (Pa); B in m."
        additionalProperties: false
        properties:
          N: {type: integer, minimum: 2}
          B: {type: number, exclusiveMinimum: 0}
          E: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
          periods: {type: number, minimum: 2}
          samples_per_period: {type: integer, minimum: 4}
          rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.1}
          method: {type: string, enum: [march, periodic], description: "steady cycle: one period from the periodic orbit (default, falls back to marching `periods`, flagged) or `periods` marched from rest"}
      fig4:
        type: object
        description: 'Rigid link under F0 cos(Omega t) and tau0 cos(Omega t + theta) (Fig. 4). SI units.'
        additionalProperties: false
        properties:
          L: {type: number, exclusiveMinimum: 0}
          radius: {type: number, exclusiveMinimum: 0}
          F0: {type: number, minimum: 0}
          tau0: {type: number, minimum: 0}
          Omega: {type: number, exclusiveMinimum: 0}
          n_theta: {type: integer, minimum: 2, maximum: 1000}
          periods: {type: integer, minimum: 2}
          samples_per_period: {type: integer, minimum: 8}
      fig5:
        type: object
        description: 'Rigid link in the travelling transverse flow of Eq. 34 (Fig. 5).'
        additionalProperties: false
        properties:
          L: {type: number, exclusiveMinimum: 0}
          radius: {type: number, exclusiveMinimum: 0}
          A_f: {type: number, minimum: 0}
          f: {type: number, exclusiveMinimum: 0}
          wavelength_over_L: {type: number, exclusiveMinimum: 0}
          periods: {type: integer, minimum: 2}
          samples_per_period: {type: integer, minimum: 8}
      fig6:
        type: object
        description: "Passive 40-link body in the flow (Fig. 6); E/delta null = the preset's."
        additionalProperties: false
        properties:
          preset: {type: string, enum: [table1, table2]}
          N: {type: integer, minimum: 2}
          E: {type: [number, 'null'], minimum: 0}
          delta: {type: [number, 'null'], minimum: 0}
          lighthill_length: {type: string, enum: [body, link]}
          A_f: {type: number, minimum: 0}
          f: {type: number, exclusiveMinimum: 0}
          wavelength_over_L: {type: number, exclusiveMinimum: 0}
          periods: {type: number, exclusiveMinimum: 1}
          samples_per_period: {type: integer, minimum: 4}
          rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.1}
          n_snapshots: {type: integer, minimum: 1, maximum: 100}
      fig7:
        type: object
        description: 'Modal analysis of the linear chain (Fig. 7).'
        additionalProperties: false
        properties:
          preset: {type: string, enum: [table1, table2]}
          N: {type: integer, minimum: 2}
          n_shapes: {type: integer, minimum: 1}
          n_weights: {type: integer, minimum: 1}
      fig8:
        type: object
        description: 'Free-free beam modes of the PM deformation (Fig. 8).'
        additionalProperties: false
        properties:
          preset: {type: string, enum: [table1, table2]}
          N: {type: integer, minimum: 4}
          periods: {type: number, minimum: 2}
          samples_per_period: {type: integer, minimum: 4}
          rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.1}
          n_modes: {type: integer, minimum: 1}
      fig9:
        type: object
        description: 'U/(L f) against the forcing frequency (Hz) (Fig. 9).'
        additionalProperties: false
        properties:
          preset: {type: string, enum: [table1, table2]}
          N: {type: integer, minimum: 2}
          B: {type: number, exclusiveMinimum: 0}
          freqs: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
          periods: {type: number, minimum: 2}
          max_periods: {type: number, minimum: 2}
          tol: {type: number, exclusiveMinimum: 0}
          samples_per_period: {type: integer, minimum: 4}
          rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.1}
          workers: {type: integer, minimum: 1, maximum: 64}
          n_insets: {type: integer, minimum: 0, maximum: 12}
          method: {type: string, enum: [march, periodic], description: "steady state: periodic orbit (default, falls back to marching, flagged) or march"}
      fig12:
        type: object
        description: 'U/(L f) and alpha against E (Pa), log-spaced (Fig. 12).'
        additionalProperties: false
        properties:
          preset: {type: string, enum: [table1, table2]}
          N: {type: integer, minimum: 2}
          B: {type: number, exclusiveMinimum: 0}
          E_min: {type: number, exclusiveMinimum: 0}
          E_max: {type: number, exclusiveMinimum: 0}
          n_E: {type: integer, minimum: 2, maximum: 1000}
          periods: {type: number, minimum: 2}
          max_periods: {type: number, minimum: 2}
          tol: {type: number, exclusiveMinimum: 0}
          samples_per_period: {type: integer, minimum: 4}
          rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.1}
          workers: {type: integer, minimum: 1, maximum: 64}
          n_harmonics: {type: integer, minimum: 1}
          method: {type: string, enum: [march, periodic], description: "steady state: periodic orbit (default, falls back to marching, flagged) or march"}
  ib_solver:
    type: object
    description: >
      Overrides of the shipped immersed-body cases (ib_solver.run.cases); every value is
      validated again, with the key named, by ib_solver.run.config.validate.
    additionalProperties: false
    properties:
      common: {$ref: "#/properties/ib_solver/$defs/overrides"}
      eel: {$ref: "#/properties/ib_solver/$defs/overrides"}
      cases:
        type: object
        description: >
          Overrides of one case by name: every shipped case (ib_solver.run.cases.CASES, a test
          keeps the two lists equal); the workflow refuses, when it starts, a case that no
          ib_solver rule runs (comparison.solver_runs), as the comparison's runs take
          comparison.resolved.overrides and comparison.resolved_3d.overrides.
        propertyNames:
          enum: [cylinder-re20, cylinder-re40, cylinder-re100, cylinder-re200,
                 channel-cylinder-re20, oscillating-cylinder, sphere-re100, eel3d, eel2d,
                 eel2d-G1, eel2d-G2, eel2d-Gglobal, cylinder-re100-amr, eel2d-amr,
                 sphere-re100-amr, eel2d-carling, eel3d-amr, eel2d-frame]
        additionalProperties: {$ref: "#/properties/ib_solver/$defs/overrides"}
    $defs:
      overrides:
        type: object
        additionalProperties: false
        properties:
          resolution: {type: number, exclusiveMinimum: 0, description: "cells per metre (1/h)"}
          dim: {type: integer, minimum: 2, maximum: 3}
          case: {type: string}
          domain:
            type: object
            additionalProperties: false
            properties:
              lower: {type: array, items: {type: number}, minItems: 2, maxItems: 3}
              upper: {type: array, items: {type: number}, minItems: 2, maxItems: 3}
              bc:
                type: array
                minItems: 2
                maxItems: 3
                items: {enum: [periodic, wall, slip, inflow-outflow]}
              inflow: {type: number}
              inflow_profile: {enum: [uniform, parabolic]}
          fluid:
            type: object
            additionalProperties: false
            properties:
              rho: {type: number, exclusiveMinimum: 0}
              mu: {type: number, minimum: 0}
              advection: {type: string}
              cfl: {type: number, exclusiveMinimum: 0, maximum: 1}
              U_inf: {type: array, items: {type: number}, minItems: 2, maxItems: 3}
              perturbation: {type: number, minimum: 0}
              workers: {type: integer, minimum: 1, maximum: 64}
              viscous_number:
                type: [number, "null"]
                exclusiveMinimum: 0
                description: "viscous time-step limit dt <= viscous_number rho h^2/(2 dim mu); null: none"
          mesh:
            type: object
            additionalProperties: false
            properties:
              patches:
                type: [array, "null"]
                items: {type: integer, minimum: 1}
                minItems: 2
                maxItems: 3
                description: "patches per axis of the single level (null: one)"
          amr:
            type: object
            additionalProperties: false
            description: "the adaptive grid (ib_solver.run.config; 1 level = uniform)"
            properties:
              levels: {type: integer, minimum: 1, maximum: 5}
              ratios:
                type: [array, "null"]
                items: {enum: [2, 4]}
              regrid_interval: {type: number, exclusiveMinimum: 0}
              tag_buffer: {type: integer, minimum: 0}
              nesting_buffer: {type: integer, minimum: 1}
              vorticity_thresholds:
                type: [array, "null"]
                items: {type: number, minimum: 0}
              efficiency: {type: number, exclusiveMinimum: 0, maximum: 1}
              combine: {type: number, exclusiveMinimum: 0, maximum: 1}
              min_patch: {type: integer, minimum: 1}
              max_patch: {type: integer, minimum: 1}
              regrid_projection: {type: boolean}
              tol: {type: number, exclusiveMinimum: 0}
              tag_bodies: {type: boolean}
              reuse_tolerance: {type: [number, "null"], minimum: 0}
              reuse_buffer: {type: integer, minimum: 0}
              point_values: {type: boolean}
          ib:
            type: object
            additionalProperties: false
            properties:
              kernel: {enum: [IB_4, IB_3]}
              projection: {type: boolean}
              deformation_velocity_time: {enum: [midpoint, end]}
          fringe:
            type: object
            additionalProperties: false
            properties:
              enabled: {type: boolean}
              x0: {type: number}
              x1: {type: number}
              sigma_max: {type: number, exclusiveMinimum: 0}
          frame:
            type: object
            additionalProperties: false
            properties:
              enabled: {type: boolean}
              tau: {type: number, exclusiveMinimum: 0}
          body:
            type: object
            additionalProperties: false
            properties:
              type: {enum: [cylinder, sphere, oscillating_cylinder, free_cylinder, eel, none]}
              centre: {type: array, items: {type: number}, minItems: 2, maxItems: 3}
              diameter: {type: number, exclusiveMinimum: 0}
              amplitude: {type: number, minimum: 0}
              frequency: {type: number, exclusiveMinimum: 0}
              gait: {enum: [G0, G1, G2, Gglobal]}
              gait_results: {type: [string, "null"]}
              length: {type: number, exclusiveMinimum: 0}
              tail_beat_frequency: {type: number, exclusiveMinimum: 0}
              ramp: {type: boolean}
              profile: {enum: [ibamr, kk]}
              kinematics: {enum: [curvature, carling, carling-graph]}
          time:
            type: object
            additionalProperties: false
            properties:
              t_end: {type: number, exclusiveMinimum: 0}
              dt_max: {type: number, exclusiveMinimum: 0}
              cfl_hard: {type: number, exclusiveMinimum: 0, maximum: 2}
              max_steps:
                type: [integer, "null"]
                minimum: 1
                description: "a run sure to take more steps than this is refused before it starts (default 1000000; null: no limit)"
          output:
            type: object
            additionalProperties: false
            properties:
              field_interval: {type: number, minimum: 0}
              points_interval: {type: number, minimum: 0}
              points_dense_interval: {type: number, minimum: 0, description: "s between the extra points frames from points_dense_from on (0 = none)"}
              points_dense_from: {type: number, minimum: 0, description: "time (s) of the first extra points frame"}
              checkpoint_interval: {type: number, minimum: 0}
              field_diag_every: {type: integer, minimum: 1}
              final_state: {type: boolean}
              state_times:
                type: array
                items: {type: number, exclusiveMinimum: 0}
                description: "times (s) at which to keep the state as state_t<time>.h5"
          analysis:
            type: object
            additionalProperties: false
            properties:
              U_ref: {type: number, exclusiveMinimum: 0}
              t_avg: {type: number, minimum: 0}
  comparison:
    type: object
    additionalProperties: false
    description: Reduced model against the resolved eel for the same gaits (comparison package).
    properties:
      gaits:
        type: ["array", "null"]
        minItems: 1
        uniqueItems: true
        items: {type: string}
        description: gait names (G0, G1, G2, Gglobal or kinematics.extra_gaits); null = all
      rank_frame: {enum: [head, com, momentum-free]}
      resolved:
        type: object
        additionalProperties: false
        properties:
          resolutions:
            type: array
            minItems: 1
            items: {type: integer, minimum: 4}
            description: cells per body length, ascending; the finest is compared
          t_end: {type: number, exclusiveMinimum: 0, description: simulated time (s)}
          snapshot_time: {type: number, minimum: 0, description: vorticity snapshot time (s)}
          field_interval: {type: number, exclusiveMinimum: 0, description: s between field frames}
          tolerance: {type: number, exclusiveMinimum: 0, description: "grid-convergence tolerance on the finest grid's relative error of U: with < 4 grids the max over the last two changes of change / (r^min(p,1) - 1) carried to the finest grid (comparison.convergence.finest_error), with >= 4 grids the least-squares uncertainty (comparison.convergence.grid_uncertainty)"}
          overrides: {type: object, description: extra ib_solver overrides}
          box: {enum: [lab, frame], description: "lab: the eel2d cases (periodic 8L x 4L); frame: eel2d-frame (periodic 5L x 2L following the eel)"}
          sequence_from:
            type: ["integer", "null"]
            minimum: 4
            description: "grid sequencing: null, or a resolution below the finest whose state at sequence_time every finer run starts from (ib_solver --init-from)"
          sequence_time: {type: number, exclusiveMinimum: 0, description: "time (s) of that state, inside (0, t_end)"}
          checkpoint_interval: {type: number, minimum: 0, description: "simulated time (s) between checkpoints of each run, from which a stopped job resumes (0 = none)"}
          points_interval: {type: number, exclusiveMinimum: 0, description: "s between body-point frames over the last points_window of each run (0.02/f by default), for the thrust distribution and the body wave (comparison.thrust)"}
          points_window: {type: number, exclusiveMinimum: 0, description: "simulated time (s) at the end of each run with those frames (one period by default)"}
          settle_tol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "a run is settled (periodic) when its last two full periods' mean speeds differ by at most this, relative; converged needs every run of the study settled"}
      resolved_3d:
        type: object
        additionalProperties: false
        description: "The resolved 3D eel (ib_solver eel3d-amr, or the uniform eel3d): one run per gait and rung; Figs. 10 and 11 in 3D from the finest rung (comparison.config.Resolved3DSettings)"
        properties:
          enabled: {type: boolean, description: "run the 3D study (rules cmp_eel3d, fig10_3d, fig11_3d; the 3D tables of compare)"}
          gaits:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: string}
            description: "gaits run in 3D: named gaits (G0, G1, G2, Gglobal) or kinematics.extra_gaits"
          resolutions:
            type: array
            minItems: 1
            uniqueItems: true
            items: {enum: [8, 16, 32, 64, 128]}
            description: "rungs, ascending: finest cells per L with the coarsest L/4 -- 8: 2 levels, ratios [2]; 16: 2, [4]; 32: 3, [4, 2]; 64: 3, [4, 4]; 128: 4, [4, 4, 2] (the paper's); |omega| > 2f refined"
          adaptive: {type: boolean, description: "true: eel3d-amr with the rung's hierarchy; false: the uniform eel3d at that resolution"}
          t_end: {type: number, exclusiveMinimum: 0, description: "simulated time (s), >= snapshot_time"}
          field_interval: {type: number, exclusiveMinimum: 0, description: "s between field and body-point frames (1/f by default); divides snapshot_time"}
          snapshot_time: {type: number, minimum: 0, description: "time (s) of Fig. 11 in 3D (the paper's 5/f)"}
          checkpoint_interval: {type: number, minimum: 0, description: "simulated time (s) between checkpoints (0.25/f by default), from which a stopped job resumes (0 = none)"}
          threshold: {type: number, exclusiveMinimum: 0, description: "isosurface |omega|/f of Fig. 11 in 3D (the paper's 4)"}
          spacing: {type: ["number", "null"], exclusiveMinimum: 0, description: "spacing (m) of the uniform box Fig. 11 resamples the hierarchy onto; null: the finest level's"}
          overrides: {type: object, description: extra ib_solver overrides of every 3D run}
      reduced:
        type: object
        additionalProperties: false
        properties:
          model: {enum: [pm, constrained]}
          N: {type: integer, minimum: 4}
          EJ: {type: number, exclusiveMinimum: 0, description: bending stiffness (N m^2)}
          damping_time: {type: number, minimum: 0, description: delta = EJ * damping_time (s)}
          K: {type: number, exclusiveMinimum: 0, description: joint penalty stiffness (N/m)}
          drag: {enum: [taylor, lighthill], description: resistive drag law of the chain}
          C_N: {type: number, exclusiveMinimum: 0}
          min_radius: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: units of L}
          periods: {type: number, minimum: 2}
          max_periods: {type: number, minimum: 2, description: continue until the speed settles, up to this}
          tol: {type: number, exclusiveMinimum: 0, description: settling tolerance (relative per-period change)}
          samples_per_period: {type: integer, minimum: 8}
          rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.1}
          max_kappa_error: {type: number, exclusiveMinimum: 0}
          periodic: {type: boolean, description: "default true; U_mean from the chain's periodic orbit (PM model; the march is the flagged fallback and gives Fig. 10's series)"}
      wake:
        type: object
        additionalProperties: false
        properties:
          threshold: {type: number, exclusiveMinimum: 0, description: "|omega| level in units of f"}
          min_cells: {type: integer, minimum: 1}
          exclusion: {type: number, minimum: 0, description: body exclusion distance (units of L)}
  ranking:
    type: object
    additionalProperties: false
    description: "The gait-ranking study (issue 27; comparison.ranking_config.RankingSettings): resolved speeds of many gaits against cheap predictors"
    properties:
      enabled: {type: boolean, description: "add the ranking_study target to rule all (false by default: hours of resolved runs)"}
      n_sample: {type: integer, minimum: 0, description: "Sobol gaits S<i> of the curvature-law box"}
      seed: {type: integer, minimum: 0, description: "seed of the scrambled Sobol sequence"}
      local_maxima:
        type: array
        items: {type: integer, minimum: 1}
        description: "1-based indices into optimise.json global.local_maxima, run as Gmax<k>"
      gaits:
        type: ["array", "null"]
        minItems: 1
        uniqueItems: true
        items: {type: string}
        description: "a subset of the study's gaits; null = all"
      resolution: {enum: [16, 32, 64, 128, 256], description: "cells per L of every gait's eel2d-amr run (coarsest L/4)"}
      fine_resolution: {enum: [16, 32, 64, 128, 256], description: "cells per L of the grid-to-grid check"}
      fine_gaits:
        type: array
        uniqueItems: true
        items: {type: string}
        description: "gaits also run at fine_resolution (none, or >= 2)"
      t_end: {type: number, exclusiveMinimum: 0, description: "simulated time (s)"}
      checkpoint_interval: {type: number, minimum: 0, description: "s between checkpoints (--restart resumes)"}
      settle_tol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "periodic when the last two periods' speeds differ by at most this (relative)"}
      extend_periods: {type: integer, minimum: 1, description: "periods (1/f) an unsettled run goes on by at a time, from its end state"}
      max_t_end: {type: ["number", "null"], exclusiveMinimum: 0, description: "s, >= t_end: the longest an unsettled run may go; null = t_end (no extension)"}
      bootstrap: {type: integer, minimum: 10, description: "bootstrap resamples of the intervals"}
      bootstrap_seed: {type: integer, minimum: 0}
      confidence: {type: number, minimum: 0.5, exclusiveMaximum: 1}
      alpha_mass: {enum: [uniform, ibamr2d, ibamr3d, kk2d, kk3d], description: "mass of alpha's com and momentum-free frames"}
      strouhal: {type: number, exclusiveMinimum: 0, description: "St* of U_strouhal = 2 A f / St*"}
      chain_variants:
        type: array
        uniqueItems: true
        items: {enum: [taylor, lighthill, taylor2d]}
      chain: {$ref: "#/properties/comparison/properties/reduced", description: "comparison.reduced overrides of the study's chains (its keys)"}
      elongated_body:
        type: object
        additionalProperties: false
        properties:
          n_s: {type: integer, minimum: 8}
          n_t: {type: integer, minimum: 8}
          t0_periods: {type: number, minimum: 0}
          mass: {enum: [uniform, ibamr2d, ibamr3d, kk2d, kk3d]}
          tail_mass: {type: ["number", "null"], exclusiveMinimum: 0, description: "added mass per length at the tail over rho L^2; null: pi b(L)^2 of the 3D eel"}
          C_N: {type: number, exclusiveMinimum: 0}
          min_radius: {type: number, exclusiveMinimum: 0, maximum: 0.5}
      fit_features:
        type: array
        items: {type: string}
        description: "predictors of the fitted predictor fit_loo (leave-one-out)"
