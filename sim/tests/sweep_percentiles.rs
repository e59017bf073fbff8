//! A sweep column's exact percentiles equal numpy's `percentile` on the same values (to 1e-12),
//! including the columns of failed runs left out; Python comes from `$GIMBALGEN_PYTHON` (`.ci/run`
//! sets it to a venv with numpy), and the test says it is skipped without it.

use gimbalgen_sim::Rng;
use gimbalgen_sim::sweep::{Statistics, SweepRow};
use std::io::Write;
use std::process::{Command, Stdio};

#[test]
fn exact_percentiles_equal_numpys() {
    let Some(python) = std::env::var_os("GIMBALGEN_PYTHON") else {
        eprintln!("skipped: GIMBALGEN_PYTHON is not set (.ci/run sets it to a venv with numpy)");
        return;
    };
    let mut rng = Rng::for_run(9, 1);
    let mut stats = Statistics::new(&["x".into()], &["y.peak".into()]);
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for run in 0..1001 {
        let failed = run % 10 == 3;
        let (x, y) = (rng.normal() * 3.0 + 1.0, rng.uniform().powi(3));
        stats.add(&SweepRow {
            run,
            params: vec![x],
            metrics: vec![if run % 7 == 0 { f64::NAN } else { y }],
            error: failed.then(|| "failed".into()),
        });
        if !failed {
            xs.push(x);
            if run % 7 != 0 {
                ys.push(y);
            }
        }
    }
    let list = |v: &[f64]| {
        let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
        format!("[{}]", items.join(","))
    };
    let script = format!(
        "import numpy as np\nfor v in ({}, {}):\n    print(' '.join(repr(float(p)) for p in np.percentile(v, [5, 50, 95])))\n",
        list(&xs),
        list(&ys)
    );
    let mut child = Command::new(python)
        .arg("-")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("GIMBALGEN_PYTHON runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(script.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let columns = stats.columns();
    for (line, column) in text.lines().zip(&columns) {
        let want: Vec<f64> = line.split(' ').map(|v| v.parse().unwrap()).collect();
        let got = [column.p5, column.median, column.p95].map(Option::unwrap);
        assert!(column.exact_percentiles);
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (g - w).abs() <= 1e-12 * w.abs().max(1.0),
                "{}: {g} vs {w}",
                column.name
            );
        }
    }
    assert_eq!(columns[0].count, xs.len());
    assert_eq!(columns[1].count, ys.len());
}
