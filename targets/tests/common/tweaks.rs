//! `// profile: key=value` lines in a case script adjust the shipped RV-M1
//! profile's TOML text (so the adjusted profile is validated like any
//! other). Shared by targets/tests/diagnostics.rs and the check/build
//! agreement test of the `phd` package (tests/check_build_agree.rs).

/// The RV-M1 profile text `base` with the script's tweaks applied.
pub fn tweaked_profile(base: &str, script: &str) -> String {
    let mut text = base.to_string();
    for tweak in script
        .lines()
        .filter_map(|l| l.strip_prefix("// profile: "))
    {
        let (from, to) = match tweak.split_once('=') {
            Some(("positions", n)) => ("positions = 629".to_string(), format!("positions = {n}")),
            Some(("program_lines", n)) => (
                "program_lines = 2048".to_string(),
                format!("program_lines = {n}"),
            ),
            Some(("unverified", "none")) => (
                r#"unverified = ["TB", "GT", "ED", "RC", "NX"]"#.to_string(),
                "unverified = []".to_string(),
            ),
            Some(("lowering", how)) => (
                r#"lowering = "repeat""#.to_string(),
                format!(r#"lowering = "{how}""#),
            ),
            Some(("robot", name)) => (
                r#"robot = "rv_m1""#.to_string(),
                format!(r#"robot = "{name}""#),
            ),
            Some(("x_max_mm", x)) => (
                "x_mm = [-700.0, 700.0]".to_string(),
                format!("x_mm = [-700.0, {x}]"),
            ),
            _ => panic!("unknown profile tweak `{tweak}`"),
        };
        assert!(text.contains(&from), "the profile has no `{from}` to tweak");
        text = text.replacen(&from, &to, 1);
    }
    text
}

/// Whether the script tweaks the profile.
pub fn has_tweaks(script: &str) -> bool {
    script.lines().any(|l| l.starts_with("// profile: "))
}
