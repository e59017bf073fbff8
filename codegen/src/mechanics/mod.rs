//! Multibody mechanics over the symbolic core: the tree, spatial algebra, and one algorithm per
//! file (articulated-body accelerations, composite-rigid-body mass matrix, Newton–Euler
//! forcing, energy, the Newton–Euler partial derivatives, the LTDL factorization, the
//! analytical Jacobians), and the base's prescribed motion.

pub mod aba;
pub mod analytical_jacobian;
pub mod base;
pub mod crba;
pub mod energy;
pub mod ltdl;
pub mod rnea;
pub mod rnea_derivatives;
pub mod spatial;
pub mod tree;
