//! The benchmarked list: every model of `gimbalgen-models`' registry, in its order, then every
//! chain, and the visitor hands over each of them once, in the same order.

use gimbalgen_benches::chain::{CHAIN_SIZES, chain_name};
use gimbalgen_benches::{Family, ModelInfo, ModelVisitor, models, visit_models};

struct Names(Vec<&'static str>);

impl ModelVisitor for Names {
    fn visit<const NS: usize, const NI: usize>(
        &mut self,
        model: &ModelInfo,
        _rhs: impl Fn(f64, &[f64; NS], &[f64; NI], &mut [f64; NS]),
    ) {
        assert_eq!((NS, NI), (model.n_states, model.n_inputs), "{}", model.name);
        self.0.push(model.name);
    }
}

#[test]
fn every_shipped_model_then_every_chain_is_listed_and_visited() {
    let all = models();
    let shipped: Vec<&str> = gimbalgen_models::MODELS.iter().map(|m| m.name()).collect();
    let mut chains: Vec<String> = CHAIN_SIZES.iter().map(|&n| chain_name(n)).collect();
    chains.sort();
    let listed: Vec<&str> = all.iter().map(|m| m.name).collect();
    assert_eq!(listed[..shipped.len()], shipped[..]);
    assert_eq!(
        listed[shipped.len()..],
        chains.iter().map(String::as_str).collect::<Vec<_>>()[..]
    );
    for m in &all[shipped.len()..] {
        let Family::Chain { links } = m.family else {
            panic!("{} is not a chain", m.name);
        };
        assert_eq!(m.name, chain_name(links));
    }
    let mut visited = Names(Vec::new());
    visit_models(&mut visited);
    assert_eq!(visited.0, listed);
}
