"""reduced_model package."""
