//! `modelDescription.xml` (FMI 2.0) of a model: every state, state derivative, input, output
//! and parameter as a `ScalarVariable` with its unit (listed in `<UnitDefinitions>`),
//! description, causality, variability and start value, in the value-reference order of
//! [`crate::refs`]; `<ModelStructure>` with the outputs' and derivatives' dependencies from
//! the structural sparsity of the exact Jacobians.

use crate::co_simulation::{CoSimulation, CosimMethod};
use crate::log::CATEGORIES;
use crate::refs::{Layout, Variable};
use std::collections::BTreeSet;
use std::fmt::Write as _;

/// A named signal of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// Name, unique among all variables.
    pub name: String,
    /// Unit as the spec writes it (`rad/s`, `N m`); empty for none.
    pub unit: String,
    /// What it is.
    pub doc: String,
}

/// Structurally nonzero `(row, column)` entries of the Jacobians `A = ∂f/∂x`, `B = ∂f/∂u`,
/// `C = ∂h/∂x`, `D = ∂h/∂u`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sparsity {
    /// Of `A`.
    pub a: Vec<(usize, usize)>,
    /// Of `B`.
    pub b: Vec<(usize, usize)>,
    /// Of `C`.
    pub c: Vec<(usize, usize)>,
    /// Of `D`.
    pub d: Vec<(usize, usize)>,
}

/// What the description says of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelInfo {
    /// The model's name (`modelName`).
    pub name: String,
    /// The binary's name (`modelIdentifier`): `binaries/<platform>/<identifier>.so`.
    pub identifier: String,
    /// The GUID the binary checks.
    pub guid: String,
    /// The model's documentation.
    pub doc: String,
    /// `generationTool`.
    pub tool: String,
    /// The time unit of the spec (`s`), for the derivatives' units.
    pub time_unit: String,
    /// States, with their start values in `initial`.
    pub states: Vec<Signal>,
    /// The spec's initial state.
    pub initial: Vec<f64>,
    /// Inputs (start 0).
    pub inputs: Vec<Signal>,
    /// Outputs.
    pub outputs: Vec<Signal>,
    /// Parameters with their default values.
    pub parameters: Vec<(Signal, f64)>,
    /// The Jacobians' sparsity.
    pub sparsity: Sparsity,
    /// The Co-Simulation integrator.
    pub cosim: CoSimulation,
    /// `<DefaultExperiment stopTime>` (s).
    pub stop_time: f64,
}

impl ModelInfo {
    /// The value-reference layout.
    pub fn layout(&self) -> Layout {
        Layout {
            states: self.states.len(),
            inputs: self.inputs.len(),
            outputs: self.outputs.len(),
            parameters: self.parameters.len(),
        }
    }

    /// Fails when two variables share a name (FMI requires unique names), naming both.
    pub fn check_names(&self) -> Result<(), String> {
        let mut seen = std::collections::HashMap::new();
        let layout = self.layout();
        for r in 0..layout.len() as u32 {
            let v = layout.variable(r).expect("within the layout");
            let (name, what) = self.name(v);
            if let Some(first) = seen.insert(name.clone(), what) {
                return Err(format!(
                    "the {what} `{name}` has the name of the {first}: FMI needs unique variable \
                     names; rename one in the spec"
                ));
            }
        }
        Ok(())
    }

    /// The name of `v` and what kind of variable it is.
    fn name(&self, v: Variable) -> (String, &'static str) {
        match v {
            Variable::State(i) => (self.states[i].name.clone(), "state"),
            Variable::Derivative(i) => (format!("der({})", self.states[i].name), "derivative"),
            Variable::Input(i) => (self.inputs[i].name.clone(), "input"),
            Variable::Output(i) => (self.outputs[i].name.clone(), "output"),
            Variable::Parameter(i) => (self.parameters[i].0.name.clone(), "parameter"),
        }
    }

    /// The unit of the derivative of a state in `unit`: `unit/s`, `rad/s` → `rad/s^2`.
    fn derivative_unit(&self, unit: &str) -> String {
        let t = &self.time_unit;
        if unit.is_empty() {
            format!("1/{t}")
        } else if unit.ends_with(&format!("/{t}")) {
            format!("{unit}^2")
        } else {
            format!("{unit}/{t}")
        }
    }

    /// The whole `modelDescription.xml`.
    pub fn to_xml(&self) -> String {
        let layout = self.layout();
        let mut x = String::new();
        let id = escape(&self.identifier);
        let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            x,
            r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" generationTool="{}" variableNamingConvention="flat" numberOfEventIndicators="0">"#,
            escape(&self.name),
            escape(&self.guid),
            escape(&self.describe()),
            escape(&self.tool),
        );
        let common = r#"canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="true""#;
        let _ = writeln!(
            x,
            r#"  <ModelExchange modelIdentifier="{id}" completedIntegratorStepNotNeeded="true" {common}/>"#
        );
        let _ = writeln!(
            x,
            r#"  <CoSimulation modelIdentifier="{id}" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" {common}/>"#
        );
        let mut units = BTreeSet::new();
        for r in 0..layout.len() as u32 {
            let unit = self.unit(layout.variable(r).expect("within the layout"));
            if !unit.is_empty() {
                units.insert(unit);
            }
        }
        if !units.is_empty() {
            let _ = writeln!(x, "  <UnitDefinitions>");
            for u in &units {
                let _ = writeln!(x, r#"    <Unit name="{}"/>"#, escape(u));
            }
            let _ = writeln!(x, "  </UnitDefinitions>");
        }
        let _ = writeln!(x, "  <LogCategories>");
        for (name, doc) in CATEGORIES {
            let _ = writeln!(
                x,
                r#"    <Category name="{name}" description="{}"/>"#,
                escape(doc)
            );
        }
        let _ = writeln!(x, "  </LogCategories>");
        let _ = writeln!(
            x,
            r#"  <DefaultExperiment startTime="0" stopTime="{:?}" tolerance="{:?}"/>"#,
            self.stop_time, self.cosim.rtol
        );
        let _ = writeln!(x, "  <ModelVariables>");
        for r in 0..layout.len() as u32 {
            self.variable_xml(&mut x, r, layout.variable(r).expect("within the layout"));
        }
        let _ = writeln!(x, "  </ModelVariables>");
        self.structure_xml(&mut x);
        let _ = writeln!(x, "</fmiModelDescription>");
        x
    }

    /// The model's documentation and what the FMU does with it.
    fn describe(&self) -> String {
        let method = match self.cosim.method {
            CosimMethod::Dopri5 => "Dormand-Prince 5(4)",
            CosimMethod::Rosenbrock => "Rosenbrock RODAS 4(3) with the exact Jacobian",
        };
        let doc = self.doc.trim();
        let sep = if doc.is_empty() { "" } else { " " };
        format!(
            "{doc}{sep}[FMU by gimbalgen: Model Exchange with the exact Jacobian as directional \
             derivatives; Co-Simulation integrates each step with {method}, relative tolerance \
             {:?} (or fmi2SetupExperiment's), absolute {:?} times it, inputs held over the \
             step. No events.]",
            self.cosim.rtol, self.cosim.atol_per_rtol
        )
    }

    fn unit(&self, v: Variable) -> String {
        match v {
            Variable::State(i) => self.states[i].unit.clone(),
            Variable::Derivative(i) => self.derivative_unit(&self.states[i].unit),
            Variable::Input(i) => self.inputs[i].unit.clone(),
            Variable::Output(i) => self.outputs[i].unit.clone(),
            Variable::Parameter(i) => self.parameters[i].0.unit.clone(),
        }
    }

    fn variable_xml(&self, x: &mut String, r: u32, v: Variable) {
        let (name, _) = self.name(v);
        let (doc, attributes, start, derivative) = match v {
            Variable::State(i) => (
                self.states[i].doc.clone(),
                r#"causality="local" variability="continuous" initial="exact""#,
                Some(self.initial[i]),
                None,
            ),
            Variable::Derivative(i) => (
                format!("time derivative of {}", self.states[i].name),
                r#"causality="local" variability="continuous" initial="calculated""#,
                None,
                Some(i + 1),
            ),
            Variable::Input(i) => (
                self.inputs[i].doc.clone(),
                r#"causality="input" variability="continuous""#,
                Some(0.0),
                None,
            ),
            Variable::Output(i) => (
                self.outputs[i].doc.clone(),
                r#"causality="output" variability="continuous" initial="calculated""#,
                None,
                None,
            ),
            Variable::Parameter(i) => (
                self.parameters[i].0.doc.clone(),
                r#"causality="parameter" variability="fixed" initial="exact""#,
                Some(self.parameters[i].1),
                None,
            ),
        };
        let doc = if doc.is_empty() {
            String::new()
        } else {
            format!(r#" description="{}""#, escape(&doc))
        };
        let _ = writeln!(x, r#"    <!-- index {} -->"#, r + 1);
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{r}"{doc} {attributes}>"#,
            escape(&name)
        );
        let mut real = String::from("      <Real");
        let unit = self.unit(v);
        if !unit.is_empty() {
            let _ = write!(real, r#" unit="{}""#, escape(&unit));
        }
        if let Some(s) = start {
            let _ = write!(real, r#" start="{s:?}""#);
        }
        if let Some(d) = derivative {
            let _ = write!(real, r#" derivative="{d}""#);
        }
        let _ = writeln!(x, "{real}/>");
        let _ = writeln!(x, "    </ScalarVariable>");
    }

    /// `<ModelStructure>`: outputs and derivatives with the states and inputs they depend on;
    /// the initial unknowns (outputs, derivatives) depend on all knowns, parameters included.
    fn structure_xml(&self, x: &mut String) {
        let layout = self.layout();
        let index = |v: Variable| layout.reference(v) + 1;
        let deps = |x_entries: &[(usize, usize)], u_entries: &[(usize, usize)], row: usize| {
            let mut list: Vec<u32> = x_entries
                .iter()
                .filter(|e| e.0 == row)
                .map(|e| index(Variable::State(e.1)))
                .chain(
                    u_entries
                        .iter()
                        .filter(|e| e.0 == row)
                        .map(|e| index(Variable::Input(e.1))),
                )
                .collect();
            list.sort_unstable();
            list.dedup();
            list.iter()
                .map(u32::to_string)
                .collect::<Vec<_>>()
                .join(" ")
        };
        let s = &self.sparsity;
        let _ = writeln!(x, "  <ModelStructure>");
        if !self.outputs.is_empty() {
            let _ = writeln!(x, "    <Outputs>");
            for i in 0..self.outputs.len() {
                let _ = writeln!(
                    x,
                    r#"      <Unknown index="{}" dependencies="{}"/>"#,
                    index(Variable::Output(i)),
                    deps(&s.c, &s.d, i)
                );
            }
            let _ = writeln!(x, "    </Outputs>");
        }
        if !self.states.is_empty() {
            let _ = writeln!(x, "    <Derivatives>");
            for i in 0..self.states.len() {
                let _ = writeln!(
                    x,
                    r#"      <Unknown index="{}" dependencies="{}"/>"#,
                    index(Variable::Derivative(i)),
                    deps(&s.a, &s.b, i)
                );
            }
            let _ = writeln!(x, "    </Derivatives>");
        }
        let mut initial: Vec<u32> = (0..self.outputs.len())
            .map(|i| index(Variable::Output(i)))
            .chain((0..self.states.len()).map(|i| index(Variable::Derivative(i))))
            .collect();
        initial.sort_unstable();
        if !initial.is_empty() {
            let _ = writeln!(x, "    <InitialUnknowns>");
            for i in initial {
                let _ = writeln!(x, r#"      <Unknown index="{i}"/>"#);
            }
            let _ = writeln!(x, "    </InitialUnknowns>");
        }
        let _ = writeln!(x, "  </ModelStructure>");
    }
}

/// `text` with the XML special characters escaped, control characters as spaces.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signal(name: &str, unit: &str) -> Signal {
        Signal {
            name: name.into(),
            unit: unit.into(),
            doc: format!("the <{name}> & more"),
        }
    }

    fn pendulum() -> ModelInfo {
        ModelInfo {
            name: "pendulum".into(),
            identifier: "pendulum".into(),
            guid: "{0}".into(),
            doc: "A \"pendulum\"".into(),
            tool: "test".into(),
            time_unit: "s".into(),
            states: vec![signal("theta", "rad"), signal("theta_dot", "rad/s")],
            initial: vec![0.5, 0.0],
            inputs: vec![signal("tau", "N m")],
            outputs: vec![signal("x_bob", "m")],
            parameters: vec![(signal("l", "m"), 2.0)],
            sparsity: Sparsity {
                a: vec![(0, 1), (1, 0)],
                b: vec![(1, 0)],
                c: vec![(0, 0)],
                d: vec![],
            },
            cosim: CoSimulation {
                method: CosimMethod::Dopri5,
                rtol: 1e-8,
                atol_per_rtol: 1e-2,
            },
            stop_time: 10.0,
        }
    }

    #[test]
    fn variables_follow_the_reference_layout_with_units_starts_and_dependencies() {
        let xml = pendulum().to_xml();
        // vr 0, 1 states; 2, 3 derivatives; 4 input; 5 output; 6 parameter
        assert!(xml.contains(r#"<ScalarVariable name="theta" valueReference="0" description="the &lt;theta&gt; &amp; more" causality="local" variability="continuous" initial="exact">"#), "{xml}");
        assert!(xml.contains(r#"<ScalarVariable name="der(theta_dot)" valueReference="3""#));
        assert!(
            xml.contains(r#"<Real unit="rad/s^2" derivative="2"/>"#),
            "{xml}"
        );
        assert!(xml.contains(r#"<ScalarVariable name="l" valueReference="6""#));
        assert!(xml.contains(r#"<Real unit="m" start="2.0"/>"#));
        assert!(xml.contains(r#"<Unit name="N m"/>"#));
        // der(theta) (index 3) depends on theta_dot (index 2); der(theta_dot) (index 4) on
        // theta (1) and tau (5); x_bob (index 6) on theta
        assert!(
            xml.contains(r#"<Unknown index="3" dependencies="2"/>"#),
            "{xml}"
        );
        assert!(
            xml.contains(r#"<Unknown index="4" dependencies="1 5"/>"#),
            "{xml}"
        );
        assert!(
            xml.contains(r#"<Unknown index="6" dependencies="1"/>"#),
            "{xml}"
        );
        assert!(xml.contains(r#"modelName="pendulum""#) && xml.contains("A &quot;pendulum&quot;"));
    }

    #[test]
    fn a_name_used_twice_is_refused_with_both_kinds() {
        let mut info = pendulum();
        info.outputs[0].name = "l".into();
        let err = info.check_names().unwrap_err();
        assert!(
            err.contains("parameter `l` has the name of the output"),
            "{err}"
        );
        assert!(pendulum().check_names().is_ok());
    }
}
