"""Immersed bodies and their coupling to the fluid (the constraint-based IB method).

``kernels`` (IB_4, IB_3 delta kernels), ``transfer`` (interpolation and spreading on a
level's patches), ``lagrangian`` (point sets, centre, inertia), ``constraint`` (rigid
projection and momentum-free deformation), ``bodies`` (rigid, moving, free and deforming
bodies), ``state`` (a body's state between steps), ``frame`` (the following frame) and
``integrator`` (the coupled step, IBAMR's ``IBHierarchyIntegrator`` with ``ConstraintIBMethod``).
"""
