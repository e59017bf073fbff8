//! Multibody mechanics over the symbolic core: the tree, spatial algebra, and one algorithm per
//! file (articulated-body accelerations, composite-rigid-body mass matrix, Newton–Euler
//! forcing, energy), and the base's prescribed motion.

pub mod aba;
pub mod base;
pub mod crba;
pub mod energy;
pub mod rnea;
pub mod spatial;
pub mod tree;
