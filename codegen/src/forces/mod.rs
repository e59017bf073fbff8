//! Force elements, one per file: each adds its generalized force or body wrench to the
//! [`Tree`](crate::mechanics::tree::Tree) and returns any potential energy it stores.

pub mod body_torque;
pub mod coulomb;
pub mod dahl;
pub mod damper;
pub mod joint_torque;
pub mod spring;
pub mod wire_drive;
