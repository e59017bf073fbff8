//! A section of the equations report in a [`Notation`]: its temporaries' definitions and its
//! equations' values, printed from the shared schedule. The Markdown and LaTeX printers use it.

use super::print::{Notation, print};
use crate::expr::{Id, Schedule};
use crate::report::{EquationsReport, Section};

/// Renders `section` of `report`: the definition of each temporary, then the value of each
/// equation.
pub fn render_section<N: Notation<Text = String>>(
    report: &EquationsReport,
    section: &Section,
    notation: &N,
) -> (Vec<String>, Vec<String>) {
    let roots: Vec<Id> = section.equations.iter().map(|e| e.value).collect();
    let schedule = Schedule::with_temps(&report.graph, &roots, &section.temps);
    let text = |terms: &[crate::expr::Term]| {
        terms
            .iter()
            .map(|t| print(notation, t).text)
            .collect::<Vec<_>>()
    };
    (text(&schedule.temps), text(&schedule.values))
}
