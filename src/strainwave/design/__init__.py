"""The design procedure: design files, the evaluation of one design (every stage and check),
suggested starting designs and the optimiser."""
