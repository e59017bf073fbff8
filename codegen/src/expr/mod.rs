//! The symbolic core: a hash-consed expression DAG with simplifying constructors, exact
//! differentiation, operation counts, the tape evaluator, and the schedule every printer
//! prints from (temporaries, sign folding, and, for the report, cancellation).

pub mod cancel;
mod count;
mod diff;
mod graph;
pub mod schedule;
mod signs;
mod tape;

pub use count::OpCount;
pub use diff::Entry;
pub use graph::{Binary, Graph, Id, Node, Unary, sign};
pub use schedule::{Schedule, Term};
pub use signs::fold_signs;
pub use tape::Tape;
