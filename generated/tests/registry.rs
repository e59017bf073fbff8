//! The registry `models.rs` writes: every shipped spec is a family in `MODELS`, recorded with
//! the digest of the spec file as it is now (so no compiled model is stale), and a family's
//! model is the module's own functions behind the runtime's `Model` trait, units and output
//! Jacobians included.

use std::path::Path;

use gimbalgen_models::{MODELS, find_model};
use gimbalgen_runtime::ModelFamily;

fn shipped_specs() -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/models");
    let mut specs: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    specs.sort();
    specs
}

#[test]
fn every_shipped_spec_is_a_registered_family_with_its_current_digest() {
    let specs = shipped_specs();
    assert_eq!(MODELS.len(), specs.len());
    for path in specs {
        let spec = gimbalgen_spec::load(&path).unwrap();
        let family = find_model(&spec.name).unwrap_or_else(|| panic!("{} missing", spec.name));
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            family.spec_digest(),
            gimbalgen_spec::digest(&text),
            "{}",
            spec.name
        );
        assert_eq!(
            Path::new(family.spec_file()).canonicalize().unwrap(),
            path.canonicalize().unwrap()
        );
        let values = gimbalgen_spec::parameter_values(&spec).unwrap();
        let numeric: Vec<&str> = family.param_names().to_vec();
        assert_eq!(numeric.len(), family.default_params().len());
        assert_eq!(numeric.len(), family.param_units().len());
        for (name, value) in numeric.iter().zip(family.default_params()) {
            let (_, v) = values.iter().find(|(n, _)| n == name).unwrap();
            assert_eq!(*v, value, "{}: default of {name}", spec.name);
        }
    }
    assert!(find_model("no_such_model").is_none());
}

#[test]
fn a_family_with_the_wrong_parameter_count_is_an_error_naming_the_model() {
    let family = find_model("double_pendulum").unwrap();
    let e = family.instantiate(&[1.0]).err().unwrap().to_string();
    let n = family.param_names().len();
    assert_eq!(
        e,
        format!("model `double_pendulum` has {n} parameters but 1 values were given")
    );
}

macro_rules! same_as_module {
    ($m:ident) => {{
        use gimbalgen_models::$m as m;
        // a parameter changed by a tenth, to see that the values given are the ones bound
        let mut values = m::Params::default().to_array();
        if let Some(v) = values.first_mut() {
            *v *= 1.1;
        }
        let p = m::Params::from_array(&values);
        let model = m::Family.instantiate(&values).unwrap();
        let x: [f64; m::N_STATES] = std::array::from_fn(|i| 0.1 + 0.05 * i as f64);
        let u: [f64; m::N_INPUTS] = std::array::from_fn(|i| 0.2 - 0.03 * i as f64);
        let (mut direct, mut through) = ([0.0; m::N_STATES], [0.0; m::N_STATES]);
        m::rhs(0.3, &x, &u, &p, &mut direct);
        model.rhs(0.3, &x, &u, &mut through);
        assert_eq!(direct, through, "{}", m::NAME);

        let mut c = [[0.0; m::N_STATES]; m::N_OUTPUTS];
        let mut d = [[0.0; m::N_INPUTS]; m::N_OUTPUTS];
        m::output_jacobians(0.3, &x, &u, &p, &mut c, &mut d);
        let (mut c2, mut d2) = (
            vec![0.0; m::N_OUTPUTS * m::N_STATES],
            vec![0.0; m::N_OUTPUTS * m::N_INPUTS],
        );
        assert!(model.output_jacobians(0.3, &x, &u, &mut c2, &mut d2));
        assert_eq!(c.as_flattened(), &c2[..], "{} C", m::NAME);
        assert_eq!(d.as_flattened(), &d2[..], "{} D", m::NAME);

        let same = |units: &[&str], unit: &dyn Fn(usize) -> String| {
            units.iter().enumerate().all(|(i, u)| unit(i) == *u)
        };
        assert!(same(&m::STATE_UNITS, &|i| model.state_unit(i).into()));
        assert!(same(&m::INPUT_UNITS, &|i| model.input_unit(i).into()));
        assert!(same(&m::OUTPUT_UNITS, &|i| model.output_unit(i).into()));
        1
    }};
}

#[test]
fn each_family_builds_the_module_model_with_its_units_and_output_jacobians() {
    let mut visited = 0;
    macro_rules! check {
        ($m:ident) => {
            visited += same_as_module!($m);
        };
    }
    gimbalgen_models::for_each_model!(check);
    assert_eq!(visited, MODELS.len());
}

#[test]
fn a_trajectory_carries_the_units_the_spec_declares() {
    use gimbalgen_models::simple_pendulum as sp;
    let model = sp::System::default();
    let traj = gimbalgen_runtime::Trajectory::new(&model);
    // simple_pendulum.json: theta in rad, tau in N m, x_bob in m.
    assert_eq!(traj.unit("t"), Some("s"));
    assert_eq!(traj.unit("theta"), Some("rad"));
    assert_eq!(traj.unit("tau"), Some("N m"));
    assert_eq!(traj.unit("x_bob"), Some("m"));
    assert_eq!(traj.unit("no_such_signal"), None);
    assert_eq!(traj.state_units.len(), traj.state_names.len());
}
