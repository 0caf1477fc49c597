//! Scenarios by name: the built-ins of sim-core first, then the custom ones users stored.
//!
//! (Looking a name up among the stored ones too is `app::scenarios`.)
//!
//! Built-in names are reserved: a stored or inline scenario may not reuse one with other
//! content, so that results grouped by scenario name never mix two different arenas.

use sim_core::{Scenario, ScenarioError};

use crate::domain::error::DomainError;

/// Longest scenario name accepted for storage.
pub const MAX_NAME_LEN: usize = 64;

/// Names of the built-in scenarios.
pub fn builtin_names() -> Vec<String> {
    sim_core::scenario::builtin_names()
        .iter()
        .map(|n| n.to_string())
        .collect()
}

/// A built-in scenario by name.
pub fn builtin(name: &str) -> Option<Scenario> {
    sim_core::scenario::builtin(name)
}

/// Validate a scenario with sim-core's rules (the error names the field).
pub fn validate(s: &Scenario) -> Result<(), ScenarioError> {
    s.validate()
}

/// A scenario name usable in URLs and CSV: 1–64 of `[A-Za-z0-9._-]`.
pub fn check_name(name: &str) -> Result<(), String> {
    if name.is_empty() || name.len() > MAX_NAME_LEN {
        return Err(format!("must be 1 to {MAX_NAME_LEN} characters"));
    }
    if !name
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'))
    {
        return Err("may only contain letters, digits, '.', '_' and '-'".into());
    }
    Ok(())
}

/// Whether `name` has the form of a generated floor's name (`generated-…`, or
/// `<scenario>-gen-s…` for a floor generated in a scenario's arena; see
/// `domain::sweeps::generated`): those names are the generator's, so a stored scenario
/// may not take one (a sweep's generated floor would otherwise meet a different content
/// under its own name).
pub fn is_generated_name(name: &str) -> bool {
    name.starts_with("generated-") || name.contains("-gen-s")
}

/// Validate a scenario sent by a client; errors are 422 with the field prefixed by
/// `prefix` (e.g. `scenario_spec`), so the client sees the path inside its own body.
pub fn validate_client(s: &Scenario, prefix: &str) -> Result<(), DomainError> {
    let join = |f: &str| {
        if prefix.is_empty() {
            f.to_string()
        } else if f.is_empty() {
            prefix.to_string()
        } else {
            format!("{prefix}.{f}")
        }
    };
    check_name(&s.name).map_err(|m| DomainError::invalid(join("name"), m))?;
    validate(s).map_err(|e| DomainError::invalid(join(&e.field), e.message))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_exist_and_validate() {
        let names = builtin_names();
        assert!(names.contains(&"scenario-1".to_string()), "{names:?}");
        for n in &names {
            validate(&builtin(n).unwrap()).unwrap();
        }
        assert!(builtin("no-such").is_none());
    }

    #[test]
    fn the_generators_names_are_recognised() {
        assert!(is_generated_name("generated-s0-r10-v3-a4"));
        assert!(is_generated_name("scenario-1-gen-s0-r10-v3"));
        assert!(!is_generated_name("my-generated-floor"));
        assert!(!is_generated_name("scenario-1"));
    }

    #[test]
    fn names_are_url_safe() {
        assert!(check_name("my-arena_2.v1").is_ok());
        assert!(check_name("").is_err());
        assert!(check_name("a/b").is_err());
        assert!(check_name(&"x".repeat(65)).is_err());
    }
}
