//! Derivation work grows with the chain as the recursions do, checked by counting (no
//! timing): doubling the chain from 32 to 64 links about doubles the right-hand side and the
//! graph of the equations (the mass matrix's `n²` entries add a little), and at most
//! quadruples the graph with the linearization by forward mode (`n²` Jacobian entries), and so
//! does the analytical route, both straight-line (its products of `M⁻¹` with the Newton–Euler
//! partials are sums over the tree, `n²`; only the factorization and `M⁻¹` are `n³`, with a
//! small constant) and with its loop stage (the default from 24 links: the solve is a loop at
//! run time, the graph has the `n²` right-hand sides). A derivation without the linearization
//! builds none of it. Before these bounds
//! held, the descriptor form alone was `n³` nodes and `check` of 100 links took 46 s.

use gimbalgen_benches::chain::{chain_name, chain_spec_json};
use gimbalgen_codegen::{
    CodegenError, DerivedModel, EmitOptions, JacobianMethod, JacobianSolve, emit_module,
};
use gimbalgen_spec::Spec;

fn chain(n: usize) -> Spec {
    gimbalgen_spec::from_str(&chain_spec_json(n), &format!("{}.json", chain_name(n)))
        .unwrap_or_else(|e| panic!("the chain spec is invalid: {e}"))
}

/// What the derivation of one chain builds.
struct Size {
    rhs_ops: usize,
    equation_nodes: usize,
    linearized_nodes: usize,
}

fn size(n: usize, method: JacobianMethod, solve: JacobianSolve) -> Size {
    let spec = chain(n);
    let mut model =
        DerivedModel::derive_equations(&spec).unwrap_or_else(|e| panic!("{}: {e}", chain_name(n)));
    assert!(!model.is_linearized() && model.jac_a.is_empty() && model.desc_m.is_empty());
    let equation_nodes = model.graph.len();
    model.linearize_solving(method, solve);
    assert!(model.is_linearized() && !model.jac_a.is_empty());
    assert_eq!(model.jacobian_method, method);
    // the stage is taken where asked for (forward mode has none)
    let staged = method == JacobianMethod::Analytical && solve != JacobianSolve::StraightLine;
    assert_eq!(model.solve_stage.is_some(), staged);
    let size = Size {
        rhs_ops: model.rhs_ops().total(),
        equation_nodes,
        linearized_nodes: model.graph.len(),
    };
    println!(
        "{}: rhs {} ops, graph {} nodes, {} with the linearization ({method:?}, {solve:?})",
        chain_name(n),
        size.rhs_ops,
        size.equation_nodes,
        size.linearized_nodes
    );
    size
}

#[test]
fn doubling_the_chain_at_most_doubles_the_equations_and_quadruples_the_linearization() {
    let forward = JacobianMethod::ForwardMode;
    let (small, big) = (
        size(32, forward, JacobianSolve::Auto),
        size(64, forward, JacobianSolve::Auto),
    );
    let ratio = |a: usize, b: usize| b as f64 / a as f64;
    let rhs = ratio(small.rhs_ops, big.rhs_ops);
    assert!(rhs <= 2.2, "rhs ops grew {rhs:.2}x from 32 to 64 links");
    let equations = ratio(small.equation_nodes, big.equation_nodes);
    assert!(
        equations <= 2.8,
        "the equations' graph grew {equations:.2}x from 32 to 64 links"
    );
    let linearized = ratio(small.linearized_nodes, big.linearized_nodes);
    assert!(
        linearized <= 4.4,
        "the linearized graph grew {linearized:.2}x from 32 to 64 links"
    );
    let analytical = JacobianMethod::Analytical;
    let straight = JacobianSolve::StraightLine;
    let (small_a, big_a) = (
        size(32, analytical, straight),
        size(64, analytical, straight),
    );
    let straight_growth = ratio(small_a.linearized_nodes, big_a.linearized_nodes);
    assert!(
        straight_growth <= 4.4,
        "the analytically linearized graph grew {straight_growth:.2}x from 32 to 64 links"
    );
    let looped = JacobianSolve::Auto;
    let (small_l, big_l) = (size(32, analytical, looped), size(64, analytical, looped));
    let square = ratio(small_l.linearized_nodes, big_l.linearized_nodes);
    assert!(
        square <= 4.4,
        "the graph with the analytical Jacobians' loop stage grew {square:.2}x from 32 to 64 links"
    );
    // The Jacobians are most of a long chain's graph: a derivation that builds them anyway
    // fails here.
    assert!(
        big.equation_nodes * 5 < big.linearized_nodes,
        "the derivation without the linearization has {} of the {} nodes",
        big.equation_nodes,
        big.linearized_nodes
    );
}

#[test]
fn emitting_the_linearization_of_a_model_derived_without_it_is_an_error() {
    let model = DerivedModel::derive_equations(&chain(2)).unwrap_or_else(|e| panic!("{e}"));
    let opts = EmitOptions {
        linearization: true,
        ..EmitOptions::default()
    };
    match emit_module(&model, &opts) {
        Err(CodegenError::NotLinearized { model }) => assert_eq!(model, "chain_2"),
        other => panic!("expected NotLinearized, got {:?}", other.map(|c| c.len())),
    }
    let opts = EmitOptions {
        linearization: false,
        ..EmitOptions::default()
    };
    let code = emit_module(&model, &opts).unwrap_or_else(|e| panic!("{e}"));
    assert!(code.contains("pub fn rhs(") && !code.contains("pub fn jacobians("));
}
