"""undulate_shared: the shared base of ``undulate``'s four packages.

What every stage of the data flow (:mod:`kinematics` -> :mod:`reduced_model`,
:mod:`ib_solver` -> :mod:`comparison`) uses and none of them owns:

* :mod:`~undulate_shared.validation` -- :class:`~undulate_shared.validation.ParameterError`
  and the ``require_*`` checks of the frozen parameter dataclasses, ``--set`` parsing;
* :mod:`~undulate_shared.cli` -- the ``--json`` output convention of every
  ``python -m <package>`` command (:func:`~undulate_shared.cli.emit`,
  :func:`~undulate_shared.cli.fail`, :func:`~undulate_shared.cli.jsonable`);
* :mod:`~undulate_shared.files` -- the one atomic-write convention: a file is written as
  ``<name>.part`` beside its target and renamed over it when complete
  (:func:`~undulate_shared.files.atomic_path`), so a failed write leaves nothing that
  looks complete;
* :mod:`~undulate_shared.catalogue` -- :class:`~undulate_shared.catalogue.Catalogue`, the
  ``(units, description)`` of datasets and table columns, looked up by name or path suffix;
* :mod:`~undulate_shared.vtkhdf` -- the VTKHDF (version 2) layout: PolyData and ImageData
  time-series writers, the reader of a PolyData series, the ``units``/``description``
  annotation of every dataset.

Every package of ``undulate`` depends on this one; it depends on none of them (NumPy, h5py
and PyYAML only), so it can be imported, tested and changed without the physics.
"""
