//! Every registered command and style has its page under docs/commands/, with
//! the same sections in the same order, and every name is registered once.

use granroast_engine::{commands, compute, fix};
use std::collections::HashSet;
use std::path::Path;

const SECTIONS: &[&str] = &[
    "## Syntax",
    "## Examples",
    "## Description",
    "## Output",
    "## Restart",
    "## Restrictions",
    "## Default",
    "## Differences from LIGGGHTS",
];

fn check_page(file: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../docs/commands")
        .join(file);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|_| panic!("missing docs page {}", path.display()));
    let mut at = 0;
    for s in SECTIONS {
        let k = text[at..]
            .find(&format!("\n{s}"))
            .unwrap_or_else(|| panic!("{file}: section '{s}' missing or out of order"));
        at += k + 1;
    }
}

fn unique<'a>(names: impl Iterator<Item = &'a str>, what: &str) {
    let mut seen = HashSet::new();
    for n in names {
        assert!(seen.insert(n), "{what} '{n}' registered twice");
    }
}

#[test]
fn every_command_has_a_page() {
    unique(commands::COMMANDS.iter().map(|(n, _)| *n), "command");
    for (name, _) in commands::COMMANDS {
        check_page(&format!("{name}.md"));
    }
}

#[test]
fn every_fix_and_compute_style_has_a_page() {
    unique(fix::STYLES.iter().map(|(n, _)| *n), "fix style");
    unique(compute::STYLES.iter().map(|(n, _)| *n), "compute style");
    for (name, _) in fix::STYLES {
        check_page(&format!("fix_{}.md", name.replace('/', "_")));
    }
    for (name, _) in compute::STYLES {
        check_page(&format!("compute_{}.md", name.replace('/', "_")));
    }
    check_page("pair_gran.md");
}

#[test]
fn not_yet_lists_do_not_overlap_the_registries() {
    for n in commands::NOT_YET {
        assert!(
            commands::find(n).is_none(),
            "command {n} is both supported and 'not yet'"
        );
    }
    for n in fix::NOT_YET {
        assert!(
            fix::find(n).is_none(),
            "fix {n} is both supported and 'not yet'"
        );
    }
    for n in compute::NOT_YET {
        assert!(
            compute::find(n).is_none(),
            "compute {n} is both supported and 'not yet'"
        );
    }
}
