# Tiny study run end to end by the tests (seconds, not minutes).
results_dir: results
kinematics: {}
