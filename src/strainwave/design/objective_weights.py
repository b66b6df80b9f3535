"""The default weights of the optimiser's objective (:class:`strainwave.design.optimise.Objective`, which
says what each weighs and why these), apart from the optimiser so that the command line can state them
in its help without loading it. No equations here."""

#: Weight of each figure in the objective: the smooth meshing area, the conjugate contact share, the
#: near-contact share (per 100 %), the largest clearance while meshing and the E_A-outside-E_D gap
#: (per 0.01 m_n).
DEFAULT_WEIGHTS = {"area": 100.0, "contact": 1.0, "near_contact": 0.01, "clearance": 0.001, "gap": 0.0}
