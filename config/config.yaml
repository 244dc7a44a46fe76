# Default study: the full reproduction, sized for a 2-core laptop.
results_dir: results
kinematics: {}
