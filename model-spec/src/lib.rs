//! The gimbalgen model spec: the JSON format that describes a mechanism (bodies on revolute,
//! universal and gimbal joints, free, prescribed and locked coordinates, force elements
//! including Dahl and LuGre friction with their own states, gravity, base acceleration,
//! user-chosen generalized speeds such as body rates, the state order, outputs), the parser for its
//! formulas, validation with messages that name the place and say what to do, the
//! [`Resolved`] view validation returns (what the code generator consumes) with the physical
//! [`Requirement`]s on parameter values it checked at the defaults (for checking values from
//! anywhere else by the same rules), and its JSON Schema.
//!
//! The format is documented in `model-spec/README.md`; the shipped models are in
//! `model-spec/models/`.
//!
//! ```
//! let text = r#"{
//!     "name": "simple_pendulum",
//!     "parameters": [
//!         { "name": "m", "value": 1.0, "unit": "kg" },
//!         { "name": "l", "value": "2 * 0.5", "unit": "m" }
//!     ],
//!     "gravity": ["0", "0", "-g"],
//!     "bodies": [{
//!         "name": "bob",
//!         "parent": "base",
//!         "joint": { "type": "revolute", "axis": "y", "coordinate": "theta" },
//!         "mass": "m",
//!         "com": [0, 0, "-l"]
//!     }],
//!     "outputs": [{ "name": "x_bob", "value": "-l * sin(theta)", "unit": "m" }]
//! }"#;
//! let spec = gimbalgen_spec::from_str(text, "pendulum.json").unwrap();
//! assert_eq!(spec.bodies[0].name, "bob");
//! assert_eq!(spec.coordinates()[0].name, "theta");
//!
//! let values = gimbalgen_spec::parameter_values(&spec).unwrap();
//! assert_eq!(values[0], ("g".to_string(), 9.80665));
//! assert_eq!(values[2], ("l".to_string(), 1.0));
//!
//! // A mistake is reported with the file, the field path and a suggestion.
//! let bad = text.replace("\"-l * sin(theta)\"", "\"-l * sin(thta)\"");
//! let err = gimbalgen_spec::from_str(&bad, "pendulum.json").unwrap_err();
//! assert!(err.to_string().starts_with("pendulum.json: outputs[0].value: unknown name `thta`"));
//! assert!(err.to_string().contains("did you mean `theta`?"));
//! ```

#![warn(missing_docs)]

pub mod ast;
mod de;
mod digest;
mod error;
mod eval;
mod excerpt;
mod formula;
mod input;
mod load;
mod locate;
mod names;
pub mod requirements;
mod resolved;
mod schema;
mod suggest;
pub mod types;
pub mod units;
mod validate;

pub use ast::{Ast, BinOp, Func};
pub use digest::digest;
pub use error::{Diagnostic, SpecError};
pub use eval::eval_ast;
pub use formula::{FormulaError, MAX_DEPTH, MAX_OPERATORS, parse_formula};
pub use input::{json_from_str, read_text, strip_bom};
pub use load::{MAX_SPEC_BYTES, from_str, load};
pub use names::{CoordinateInfo, Declaration, Motion, NameRef, RATE_SUFFIX, RESERVED_NAMES};
pub use requirements::{Requirement, Rule, Violation};
pub use resolved::{
    AuxiliaryState, Resolved, ResolvedCoordinate, ResolvedSpeed, SpeedKind, StateRef,
};
pub use schema::json_schema;
pub use suggest::did_you_mean;
pub use types::*;
pub use units::{UNIT_GRAMMAR, Unit, UnitError, conversion_factor, parse_unit, quotient};
pub use validate::{parameter_values, validate};
