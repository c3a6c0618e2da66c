//! ride-iso
