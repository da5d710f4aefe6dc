//! The Dahlquist test FMU of the layer (to be written).
