# kinematics rules: alpha_table, gaits, optimise (filled by the kinematics work)
