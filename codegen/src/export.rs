//! Writers of a [`Linearization`] for other tools, beside its JSON
//! ([`Linearization::to_json`]): a MATLAB/Octave script, a python-control snippet, CSV, and a
//! text table for people. Every number is written in Rust's shortest round-trip form, so each
//! format reads back to exactly the matrices computed.
//!
//! ```
//! use gimbalgen_codegen::{Evaluator, linearize};
//!
//! let spec = gimbalgen_spec::from_str(r#"{
//!     "name": "pendulum",
//!     "parameters": [{"name": "l", "value": 2.0}],
//!     "inputs": [{"name": "tau"}],
//!     "gravity": [0, 0, "-g"],
//!     "bodies": [{"name": "bob", "parent": "base", "mass": 1.0, "com": [0, 0, "-l"],
//!                 "joint": {"type": "revolute", "axis": "y", "coordinate": "theta"}}],
//!     "forces": [{"type": "actuator", "coordinate": "theta", "torque": "tau"}]
//! }"#, "pendulum.json").unwrap();
//! let eval = Evaluator::from_spec(&spec).unwrap();
//! let lin = linearize(&eval, 0.0, &[0.0, 0.0], &[0.0]).unwrap();
//! let m = lin.to_matlab();
//! assert!(m.contains("state_names = {'theta', 'theta_dot'};"));
//! assert!(m.contains("state_units = {'rad', 'rad/s'};"));
//! assert!(lin.to_python().contains("sys = control.ss(A, B, C, D"));
//! ```

use crate::linearize::Linearization;

/// A number as MATLAB, Python and CSV read it back exactly (`-0` as `0`).
fn num(v: f64) -> String {
    format!("{:?}", v + 0.0)
}

/// A matrix with its name, row names and column names.
type Block<'a> = (&'static str, &'a [Vec<f64>], &'a [String], &'a [String]);

/// The matrices in the order the formats list them.
fn blocks(lin: &Linearization) -> [Block<'_>; 7] {
    let (x, u, y) = (&lin.states, &lin.inputs, &lin.outputs);
    [
        ("A", &lin.a, x, x),
        ("B", &lin.b, x, u),
        ("C", &lin.c, y, x),
        ("D", &lin.d, y, u),
        ("M", &lin.m, x, x),
        ("K", &lin.k, x, x),
        ("Cu", &lin.c_u, x, u),
    ]
}

/// What each matrix is, for comments.
fn meaning(name: &str) -> &'static str {
    match name {
        "A" => "df/dx: rows d/dt of each state, columns the states",
        "B" => "df/du: rows d/dt of each state, columns the inputs",
        "C" => "dh/dx: rows the outputs, columns the states",
        "D" => "dh/du: rows the outputs, columns the inputs",
        "M" => "descriptor form M dx/dt = K x + Cu u: the mass matrix",
        "K" => "descriptor form: K = M A",
        _ => "descriptor form: Cu = M B",
    }
}

/// The operating point in one line, naming the nonzero values only.
fn point(lin: &Linearization) -> String {
    let list = |what: &str, names: &[String], values: &[f64]| {
        let set: Vec<String> = names
            .iter()
            .zip(values)
            .filter(|(_, v)| **v != 0.0)
            .map(|(n, v)| format!("{n} = {}", num(*v)))
            .collect();
        match (names.is_empty(), set.is_empty()) {
            (true, _) => format!("no {what}s"),
            (false, true) => format!("every {what} 0"),
            (false, false) => format!("{} (other {what}s 0)", set.join(", ")),
        }
    };
    format!(
        "t = {}, {}, {}",
        num(lin.t),
        list("state", &lin.states, &lin.x),
        list("input", &lin.inputs, &lin.u)
    )
}

impl Linearization {
    /// A MATLAB/Octave script defining `A`, `B`, `C`, `D`, the descriptor form `M`, `K`, `Cu`,
    /// the operating point `x0`, `u0`, the state derivative there `f0`, and the cell arrays
    /// `state_names`, `input_names`, `output_names`, `state_units`, `input_units`,
    /// `output_units`. Run it (or `run('file.m')`); in MATLAB with the Control System Toolbox
    /// it also builds `sys = ss(A, B, C, D, 'StateName', state_names, 'StateUnit',
    /// state_units, ...)` with every name and unit set (Octave's `ss` takes no units: there the
    /// script stops at the matrices).
    pub fn to_matlab(&self) -> String {
        let mut out = format!(
            "% Linearization of `{}` by gimbalgen.\n% Operating point: {}.\n",
            self.model,
            point(self)
        );
        if !self.nonsmooth.is_empty() {
            out += &format!(
                "% Derivatives of non-smooth terms taken as zero: {}.\n",
                self.nonsmooth.join(", ")
            );
        }
        let cell = |names: &[String]| {
            let items: Vec<String> = names
                .iter()
                .map(|n| format!("'{}'", n.replace('\'', "''")))
                .collect();
            format!("{{{}}}", items.join(", "))
        };
        out += &format!("state_names = {};\n", cell(&self.states));
        out += &format!("input_names = {};\n", cell(&self.inputs));
        out += &format!("output_names = {};\n", cell(&self.outputs));
        out += &format!("state_units = {};\n", cell(&self.state_units));
        out += &format!("input_units = {};\n", cell(&self.input_units));
        out += &format!("output_units = {};\n", cell(&self.output_units));
        let row = |v: &[f64]| v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", ");
        out += &format!("x0 = [{}]';\n", row(&self.x));
        out += &format!("u0 = [{}]';\n", row(&self.u));
        out += "% f0 = f(x0, u0), the state derivative at the point (0 at an equilibrium)\n";
        out += &format!("f0 = [{}]';\n", row(&self.f0));
        for (name, m, rows, cols) in blocks(self) {
            out += &format!("% {name} = {}\n", meaning(name));
            if rows.is_empty() || cols.is_empty() {
                out += &format!("{name} = zeros({}, {});\n", rows.len(), cols.len());
                continue;
            }
            let lines: Vec<String> = m.iter().map(|r| format!("  {}", row(r))).collect();
            out += &format!("{name} = [\n{}\n];\n", lines.join(";\n"));
        }
        out += "% The state-space model with names and units (MATLAB's Control System Toolbox).\n\
                if ~exist('OCTAVE_VERSION', 'builtin') && ~isempty(which('ss'))\n  \
                sys = ss(A, B, C, D, 'StateName', state_names, 'StateUnit', state_units, ...\n    \
                'InputName', input_names, 'InputUnit', input_units, ...\n    \
                'OutputName', output_names, 'OutputUnit', output_units);\n\
                end\n";
        out
    }

    /// A Python snippet for python-control: numpy arrays `A`, `B`, `C`, `D`, `M`, `K`, `Cu`,
    /// `x0`, `u0`, `f0 = f(x0, u0)`, the name lists, a dict `units` from every state, input
    /// and output name to its unit (python-control has no units of its own), and
    /// `sys = control.ss(A, B, C, D, states=..., inputs=..., outputs=..., name=...)`.
    pub fn to_python(&self) -> String {
        let mut out = format!(
            "# Linearization of `{}` by gimbalgen.\n# Operating point: {}.\n",
            self.model,
            point(self)
        );
        if !self.nonsmooth.is_empty() {
            out += &format!(
                "# Derivatives of non-smooth terms taken as zero: {}.\n",
                self.nonsmooth.join(", ")
            );
        }
        out += "import numpy as np\nimport control\n\n";
        let list = |names: &[String]| {
            let items: Vec<String> = names.iter().map(|n| py_str(n)).collect();
            format!("[{}]", items.join(", "))
        };
        out += &format!("state_names = {}\n", list(&self.states));
        out += &format!("input_names = {}\n", list(&self.inputs));
        out += &format!("output_names = {}\n", list(&self.outputs));
        let units: Vec<String> = self
            .signals_with_units()
            .map(|(n, u)| format!("    {}: {},", py_str(n), py_str(u)))
            .collect();
        out += &format!("units = {{\n{}\n}}\n", units.join("\n"));
        let row = |v: &[f64]| v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", ");
        out += &format!("x0 = np.array([{}])\n", row(&self.x));
        out += &format!("u0 = np.array([{}])\n", row(&self.u));
        out += "# f0 = f(x0, u0), the state derivative at the point (0 at an equilibrium)\n";
        out += &format!("f0 = np.array([{}])\n", row(&self.f0));
        for (name, m, rows, cols) in blocks(self) {
            out += &format!("# {name} = {}\n", meaning(name));
            if rows.is_empty() || cols.is_empty() {
                out += &format!("{name} = np.zeros(({}, {}))\n", rows.len(), cols.len());
                continue;
            }
            let lines: Vec<String> = m.iter().map(|r| format!("    [{}],", row(r))).collect();
            out += &format!("{name} = np.array([\n{}\n])\n", lines.join("\n"));
        }
        out += &format!(
            "\nsys = control.ss(A, B, C, D, states=state_names, inputs=input_names, \
             outputs=output_names, name={})\n",
            py_str(&self.model)
        );
        out
    }

    /// CSV: one block per matrix (`A`, `B`, `C`, `D`, `M`, `K`, `Cu`), blocks separated by an
    /// empty line. A block's header row is the matrix name followed by its column names; each
    /// row after it starts with the row name. The operating point comes first as the blocks
    /// `x0`, `u0` and `f0 = f(x0, u0)` (header of names, one row `value`); the last block,
    /// `units`, has every state, input and output name in its header and their units in its
    /// one row `unit`.
    pub fn to_csv(&self) -> String {
        let mut blocks_out = Vec::new();
        for (name, names, values) in [
            ("x0", &self.states, &self.x),
            ("u0", &self.inputs, &self.u),
            ("f0", &self.states, &self.f0),
        ] {
            let mut b = csv_row(name, names.iter().map(|n| csv_field(n)));
            b += &csv_row("value", values.iter().map(|&v| num(v)));
            blocks_out.push(b);
        }
        for (name, m, rows, cols) in blocks(self) {
            let mut b = csv_row(name, cols.iter().map(|n| csv_field(n)));
            for (r, values) in rows.iter().zip(m) {
                b += &csv_row(&csv_field(r), values.iter().map(|&v| num(v)));
            }
            blocks_out.push(b);
        }
        let (names, units): (Vec<&str>, Vec<&str>) = self.signals_with_units().unzip();
        let mut b = csv_row("units", names.into_iter().map(csv_field));
        b += &csv_row("unit", units.into_iter().map(csv_field));
        blocks_out.push(b);
        blocks_out.join("\n")
    }

    /// Every state, input and output name with its unit, in that order.
    pub fn signals_with_units(&self) -> impl Iterator<Item = (&str, &str)> {
        fn pairs<'a>(
            names: &'a [String],
            units: &'a [String],
        ) -> impl Iterator<Item = (&'a str, &'a str)> {
            let unit = |i: usize| units.get(i).map_or("", String::as_str);
            names
                .iter()
                .enumerate()
                .map(move |(i, n)| (n.as_str(), unit(i)))
        }
        pairs(&self.states, &self.state_units)
            .chain(pairs(&self.inputs, &self.input_units))
            .chain(pairs(&self.outputs, &self.output_units))
    }

    /// A, B (and C, D when the model has outputs) as aligned tables with the state, input and
    /// output names, for reading in a terminal; numbers to 6 significant digits.
    pub fn to_table(&self) -> String {
        let mut out = format!("linearization of `{}` at {}\n", self.model, point(self));
        if !self.nonsmooth.is_empty() {
            out += &format!(
                "derivatives of non-smooth terms taken as zero: {}\n",
                self.nonsmooth.join(", ")
            );
        }
        out += &equilibrium_line(self);
        let shown = if self.outputs.is_empty() { 2 } else { 4 };
        for (name, m, rows, cols) in blocks(self).into_iter().take(shown) {
            out += &format!("\n{name} = {}\n", meaning(name));
            out += &table(m, rows, cols);
        }
        out
    }
}

/// The table's line on `f0`: an equilibrium, or the largest derivatives that do not vanish.
fn equilibrium_line(lin: &Linearization) -> String {
    let mut set: Vec<(usize, f64)> = lin
        .f0
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, v)| *v != 0.0)
        .collect();
    if set.is_empty() {
        return "f0 = f(x0, u0): every state derivative 0 (an equilibrium)\n".into();
    }
    set.sort_by(|p, q| q.1.abs().total_cmp(&p.1.abs()));
    let shown: Vec<String> = set
        .iter()
        .take(3)
        .map(|&(i, v)| format!("d/dt {} = {}", lin.states[i], short(v)))
        .collect();
    let more = match set.len() {
        n if n > 3 => format!(" and {} more", n - 3),
        _ => String::new(),
    };
    format!("f0 = f(x0, u0): {}{more}\n", shown.join(", "))
}

/// A Python string literal (JSON's escapes are Python's).
fn py_str(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| format!("{s:?}"))
}

/// A CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One CSV line: `first`, then the fields.
fn csv_row(first: &str, rest: impl Iterator<Item = String>) -> String {
    let mut line = first.to_string();
    for f in rest {
        line.push(',');
        line += &f;
    }
    line.push('\n');
    line
}

/// A number to 6 significant digits, trailing zeros dropped; exponent form outside
/// `[1e-4, 1e6)`.
fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.5e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

/// A matrix as a table: a header of column names, then one line per row led by its name.
fn table(m: &[Vec<f64>], rows: &[String], cols: &[String]) -> String {
    if rows.is_empty() || cols.is_empty() {
        return format!("({}×{}, empty)\n", rows.len(), cols.len());
    }
    let cells: Vec<Vec<String>> = m
        .iter()
        .map(|r| r.iter().map(|&v| short(v)).collect())
        .collect();
    let lead = rows.iter().map(|r| r.chars().count()).max().unwrap_or(0);
    let widths: Vec<usize> = (0..cols.len())
        .map(|j| {
            cells
                .iter()
                .map(|r| r[j].chars().count())
                .chain([cols[j].chars().count()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = format!("{:lead$}", "");
    for (c, w) in cols.iter().zip(&widths) {
        out += &format!("  {c:>w$}");
    }
    out.push('\n');
    for (name, r) in rows.iter().zip(&cells) {
        out += &format!("{name:<lead$}");
        for (v, w) in r.iter().zip(&widths) {
            out += &format!("  {v:>w$}");
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers_keep_six_significant_digits() {
        assert_eq!(short(0.0), "0");
        assert_eq!(short(1.0), "1");
        assert_eq!(short(-0.0310559006), "-0.0310559");
        assert_eq!(short(123456.7), "123457");
        assert_eq!(short(2.5e-7), "2.5e-7");
        assert_eq!(short(-3.2e9), "-3.2e9");
    }

    #[test]
    fn csv_fields_with_commas_are_quoted() {
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("x"), "x");
    }
}
