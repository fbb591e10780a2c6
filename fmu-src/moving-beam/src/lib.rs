//! The MovingCantileverBeam FMU.
