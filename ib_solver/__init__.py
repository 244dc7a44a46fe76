"""ib_solver package."""
