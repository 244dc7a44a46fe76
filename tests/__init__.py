"""Test suite of undulate (a package, so that tests/<name>/ does not shadow the package <name>)."""
