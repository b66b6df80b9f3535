"""The command line: ``strainwave design|plot|report|suggest|optimise|export`` (see :mod:`.main`)."""
