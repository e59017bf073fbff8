//! The mass matrix of a compiled model: the registry's [`ModelFamily`] has no mass matrix (the
//! runtime's `Model` trait has none), but every generated module has the function
//! `mass_matrix`, reached here by the module's name through `for_each_model!`.
//!
//! [`ModelFamily`]: gimbalgen_runtime::ModelFamily

/// `M(t, x, u)` of the compiled model whose module is `module`, row-major, with parameters
/// `params` (in the module's order); `None` for an unknown module or arrays of the wrong size.
pub fn mass_matrix(
    module: &str,
    (t, x, u): (f64, &[f64], &[f64]),
    params: &[f64],
) -> Option<Vec<f64>> {
    macro_rules! mass_of {
        ($m:ident) => {
            if module == stringify!($m) {
                use gimbalgen_models::$m as g;
                let x: &[f64; g::N_STATES] = x.try_into().ok()?;
                let u: &[f64; g::N_INPUTS] = u.try_into().ok()?;
                let p = g::Params::from_array(params.try_into().ok()?);
                let mut m = [[0.0; g::N_SPEEDS]; g::N_SPEEDS];
                g::mass_matrix(t, x, u, &p, &mut m);
                return Some(m.iter().flatten().copied().collect());
            }
        };
    }
    gimbalgen_models::for_each_model!(mass_of);
    None
}

/// The number of free coordinates of the compiled model whose module is `module`.
pub fn n_speeds(module: &str) -> Option<usize> {
    macro_rules! speeds_of {
        ($m:ident) => {
            if module == stringify!($m) {
                return Some(gimbalgen_models::$m::N_SPEEDS);
            }
        };
    }
    gimbalgen_models::for_each_model!(speeds_of);
    None
}
