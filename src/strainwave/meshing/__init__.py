"""Meshing: envelopes of the moving FS tooth (Eq. 5), the CS wall, contact and clearance, the design checks,
and the brute-force swept boundary that checks them."""
