"""The drive: wave generators (Eq. 2-3 and others) and the kinematics of the FS tooth relative to the CS (Eq. 4)."""
