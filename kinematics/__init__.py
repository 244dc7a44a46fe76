"""kinematics: prescribed eel kinematics and the objective α (Bhalla et al. 2013, §3.3.2).

Modules, in data-flow order:

* :mod:`~kinematics.curvature_law` — Eq. 55 and the :class:`Gait` parameters;
* :mod:`~kinematics.gaits` — the gait registry: the named gaits G0/G1 (and
  G2/Gglobal from a saved optimisation) and the config's extra gaits;
* :mod:`~kinematics.backbone` — the unit-speed backbone and its analytic
  velocities (cumulative Simpson, fourth order);
* :mod:`~kinematics.frames` — head-anchored, centre-of-mass and
  momentum-free frames;
* :mod:`~kinematics.travelling_wave` — Eq. 11 and the chain's preferred
  curvature;
* :mod:`~kinematics.alpha` — α (Eq. 24) and the self-contact test;
* :mod:`~kinematics.optimise` — local (G2) and global (Gglobal) maximisation;
* :mod:`~kinematics.body` — eel width/height profiles and Lagrangian lattices;
* :mod:`~kinematics.io`, :mod:`~kinematics.plots`, :mod:`~kinematics.tables`,
  :mod:`~kinematics.config`, :mod:`~kinematics.pipeline`,
  :mod:`~kinematics.cli` — files, figures, the α table, the config section,
  the Snakemake entry points and ``python -m kinematics``.
"""
