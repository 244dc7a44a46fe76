# comparison rules: fig10, fig11, compare (issue 5)
