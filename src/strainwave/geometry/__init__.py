"""Tooth geometry: planar curves, the basic racks (Fig. 1) and the flexspline tooth they generate (Eq. 1)."""
