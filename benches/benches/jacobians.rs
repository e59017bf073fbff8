//! The emitted `jacobians` (full `A`, `B`) of the 8- and 16-link chains: by the analytical
//! derivatives of the recursive algorithms (`analytical`) and, with the feature
//! `jacobian-baseline`, by forward mode (`forward`), at the same random state, in one criterion
//! group per chain. Before timing, the two are held together (to 1e-10 of the largest entry).
//!
//! `cargo bench -p gimbalgen-benches --features jacobian-baseline --bench jacobians -- --noplot`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gimbalgen_benches::{chain_8_analytical, chain_16_analytical};
use gimbalgen_test_support::Rng;

#[cfg(feature = "jacobian-baseline")]
use gimbalgen_benches::{chain_8_forward, chain_16_forward};

/// `A` and `B` of module `$m` at `(x, u)`, flattened.
macro_rules! jacobians_of {
    ($m:ident, $x:expr, $u:expr) => {{
        let (mut a, mut b) = (
            [[0.0; $m::N_STATES]; $m::N_STATES],
            [[0.0; $m::N_INPUTS]; $m::N_STATES],
        );
        $m::jacobians(0.25, $x, $u, &$m::Params::default(), &mut a, &mut b);
        a.iter()
            .map(|r| &r[..])
            .chain(b.iter().map(|r| &r[..]))
            .flatten()
            .copied()
            .collect::<Vec<f64>>()
    }};
}

/// Times `$m::jacobians` as `$label` in `$group`.
macro_rules! bench_jacobians {
    ($group:expr, $label:expr, $m:ident, $x:expr, $u:expr) => {{
        let p = $m::Params::default();
        $group.bench_function($label, |bench| {
            let (mut a, mut b) = (
                [[0.0; $m::N_STATES]; $m::N_STATES],
                [[0.0; $m::N_INPUTS]; $m::N_STATES],
            );
            bench.iter(|| {
                $m::jacobians(
                    black_box(0.25),
                    black_box($x),
                    black_box($u),
                    &p,
                    &mut a,
                    &mut b,
                );
                black_box((&a, &b));
            })
        });
    }};
}

/// One group per chain: `analytical`, and `forward` with the baseline feature.
macro_rules! chain_group {
    ($c:expr, $name:expr, $analytical:ident, $forward:ident) => {{
        let mut rng = Rng::new(0x5EED);
        let x = rng.state::<{ $analytical::N_STATES }>();
        let u = rng.input::<{ $analytical::N_INPUTS }>();
        #[cfg(feature = "jacobian-baseline")]
        {
            let (got, want) = (
                jacobians_of!($analytical, &x, &u),
                jacobians_of!($forward, &x, &u),
            );
            let scale = want.iter().fold(1f64, |m, v| m.max(v.abs()));
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                assert!(
                    (g - w).abs() <= 1e-10 * scale,
                    "{}: entry {k}: {g} vs {w}",
                    $name
                );
            }
        }
        let _ = jacobians_of!($analytical, &x, &u);
        let mut group = $c.benchmark_group(format!("{}_jacobians", $name));
        group.measurement_time(Duration::from_secs(4));
        bench_jacobians!(group, "analytical", $analytical, &x, &u);
        #[cfg(feature = "jacobian-baseline")]
        bench_jacobians!(group, "forward", $forward, &x, &u);
        group.finish();
    }};
}

fn jacobians(c: &mut Criterion) {
    chain_group!(c, "chain_8", chain_8_analytical, chain_8_forward);
    chain_group!(c, "chain_16", chain_16_analytical, chain_16_forward);
}

criterion_group!(benches, jacobians);
criterion_main!(benches);
