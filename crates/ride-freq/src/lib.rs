//! ride-freq
