//! The reports' studies: the code that belongs to one seed model rather than to any model, kept
//! here so the generic modules carry no seed names.
//!
//! * [`balloon_pointing_law`]: the 1988 balloon report's three-axis pointing law (Lightsey &
//!   Polites), built from the general control blocks; scenario files select it as the
//!   `pointing_law` controller.
//! * [`micom_base_motion`]: the MICOM mirror's base-motion study (the mount pitching, analog
//!   loops on the gyros), which tests, an example and a benchmark share; it finds its inputs
//!   and states by name in any model.

pub mod balloon_pointing_law;
pub mod micom_base_motion;
