//! The symbolic core: a hash-consed expression DAG with simplifying constructors, exact
//! differentiation, operation counts, and the tape evaluator.

mod count;
mod diff;
mod graph;
mod tape;

pub use count::OpCount;
pub use diff::Entry;
pub use graph::{Binary, Graph, Id, Node, Unary, sign};
pub use tape::Tape;
