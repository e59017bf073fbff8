use gimbalgen_codegen::DerivedModel;
use gimbalgen_codegen::expr::OpCount;
use std::collections::HashMap;
#[test]
fn experiment() {
    for name in [
        "balloon_pointing",
        "simple_pendulum",
        "rate_gyro",
        "gimbal_chain",
    ] {
        let spec = gimbalgen_spec::load(std::path::Path::new(&format!(
            "{}/../model-spec/models/{name}.json",
            env!("CARGO_MANIFEST_DIR")
        )))
        .unwrap();
        let mut m = DerivedModel::derive(&spec).unwrap();
        let l = m.layout.clone();
        let mut map = HashMap::new();
        for i in 0..l.states.len() {
            let z = m.graph.constant(l.initial[i]);
            map.insert(l.state_var(i), z);
        }
        for i in 0..l.inputs.len() {
            let z = m.graph.zero();
            map.insert(l.input_var(i), z);
        }
        for (label, set) in [
            ("A", m.jac_a.clone()),
            ("B", m.jac_b.clone()),
            ("M", m.desc_m.clone()),
            ("K", m.desc_k.clone()),
            ("C", m.desc_c.clone()),
        ] {
            let ids: Vec<_> = set.iter().map(|e| e.2).collect();
            let sub = m.graph.substitute(&ids, &map);
            let nz = sub.iter().filter(|&&i| !m.graph.is_const(i, 0.0)).count();
            println!(
                "{name} {label}: {} entries, {} nonzero at op, ops before {} after {}",
                ids.len(),
                nz,
                OpCount::of(&m.graph, &ids).total(),
                OpCount::of(&m.graph, &sub).total()
            );
        }
        let mass = m.mass_matrix_flat();
        let sub = m.graph.substitute(&mass, &map);
        println!(
            "{name} mass ops {} at op {}",
            OpCount::of(&m.graph, &mass).total(),
            OpCount::of(&m.graph, &sub).total()
        );
        println!(
            "{name} rhs {} forcing {}",
            OpCount::of(&m.graph, &m.rhs).total(),
            OpCount::of(&m.graph, &m.forcing).total()
        );
    }
}
