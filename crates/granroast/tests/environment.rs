//! The program and its environment: `variable NAME getenv VAR` reads the environment
//! when it is used, and the program starts again once with glibc's malloc set to back
//! its heap with transparent huge pages (`GLIBC_TUNABLES=glibc.malloc.hugetlb=1`, see
//! the program's `huge_pages` module), keeping its arguments and standard input, and
//! leaving a `GLIBC_TUNABLES` that already names the tunable as it is.

use std::io::Write;
use std::process::{Command, Stdio};

/// Run granroast with `args`, `script` on its standard input and `env` set (`None`:
/// removed); returns its standard output, after checking that it succeeded.
fn run(args: &[&str], script: &str, env: &[(&str, Option<&str>)]) -> String {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_granroast"));
    cmd.current_dir(dir.path())
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    for (k, v) in env {
        match v {
            Some(v) => cmd.env(k, v),
            None => cmd.env_remove(k),
        };
    }
    let mut child = cmd.spawn().expect("start granroast");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(script.as_bytes())
        .expect("write the script");
    let out = child.wait_with_output().expect("wait for granroast");
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "granroast failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// The text between `[` and `]` of the printed line that starts with `marker`.
fn printed(out: &str, marker: &str) -> String {
    let line = out
        .lines()
        .find(|l| l.starts_with(marker))
        .unwrap_or_else(|| panic!("no line {marker} in\n{out}"));
    line[marker.len()..]
        .trim_start_matches('[')
        .trim_end_matches(']')
        .to_string()
}

#[test]
fn getenv_variables_read_the_environment_when_used() {
    let script = "variable a getenv GRANROAST_TEST_A\nvariable b getenv GRANROAST_TEST_UNSET\n\
                  print \"A=[${a}]\"\nprint \"B=[${b}]\"\nvariable a getenv GRANROAST_TEST_C\n\
                  print \"C=[${a}]\"\n";
    let env = [
        ("GRANROAST_TEST_A", Some("bed 1")),
        ("GRANROAST_TEST_UNSET", None),
        ("GRANROAST_TEST_C", Some("third")),
    ];
    let out = run(&["-log", "none"], script, &env);
    assert_eq!(printed(&out, "A="), "bed 1");
    assert_eq!(printed(&out, "B="), "");
    assert_eq!(printed(&out, "C="), "third");
}

#[test]
fn the_restart_for_huge_pages_keeps_arguments_and_input() {
    let script = "variable t getenv GLIBC_TUNABLES\nprint \"T=[${t}]\"\nprint \"N=[${n}]\"\n";
    let args = ["-log", "none", "-var", "n", "two words"];
    let fresh = run(&args, script, &[("GLIBC_TUNABLES", None)]);
    let given = run(
        &args,
        script,
        &[("GLIBC_TUNABLES", Some("glibc.malloc.hugetlb=0"))],
    );
    let other = run(
        &args,
        script,
        &[("GLIBC_TUNABLES", Some("glibc.malloc.arena_max=2"))],
    );
    for out in [&fresh, &given, &other] {
        assert_eq!(printed(out, "N="), "two words", "{out}");
        // the program's first line, once: it started again before printing anything
        assert_eq!(out.matches("granroast 0.").count(), 1, "{out}");
    }
    assert_eq!(printed(&given, "T="), "glibc.malloc.hugetlb=0");
    if cfg!(all(target_os = "linux", target_env = "gnu")) {
        assert_eq!(printed(&fresh, "T="), "glibc.malloc.hugetlb=1");
        assert_eq!(
            printed(&other, "T="),
            "glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1"
        );
    } else {
        assert_eq!(printed(&fresh, "T="), "");
    }
}
