//! `docs/cases.md`'s key table is `wcmps keys`'s output (issue 34): the schema, the validator's
//! ranges and the documentation come from one list (`src/config/keys.rs`).

use std::path::Path;
use std::process::Command;

const BEGIN: &str = "<!-- BEGIN wcmps keys -->\n";
const END: &str = "<!-- END wcmps keys -->";

#[test]
fn docs_cases_md_holds_the_output_of_wcmps_keys() {
    let o = Command::new(env!("CARGO_BIN_EXE_wcmps"))
        .arg("keys")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let printed = String::from_utf8(o.stdout).unwrap();
    assert!(printed.starts_with("| key | type | unit | default | allowed | meaning |\n"));

    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cases.md");
    let doc = std::fs::read_to_string(&path).unwrap();
    let start = doc
        .find(BEGIN)
        .unwrap_or_else(|| panic!("docs/cases.md has no line `{}`", BEGIN.trim_end()))
        + BEGIN.len();
    let end = start
        + doc[start..]
            .find(END)
            .unwrap_or_else(|| panic!("docs/cases.md has no line `{END}` after the BEGIN line"));
    if doc[start..end] == printed {
        return;
    }
    if std::env::var_os("WCMPS_KEYS_WRITE").is_some() {
        let new = format!("{}{printed}{}", &doc[..start], &doc[end..]);
        std::fs::write(&path, new).unwrap();
        println!("wrote the table of `wcmps keys` into {}", path.display());
        return;
    }
    let first = doc[start..end]
        .lines()
        .zip(printed.lines())
        .find(|(a, b)| a != b)
        .map(|(a, b)| format!("docs/cases.md: {a}\nwcmps keys:    {b}"))
        .unwrap_or_else(|| "(one has more lines than the other)".into());
    panic!(
        "docs/cases.md's key table differs from `wcmps keys`; first difference:\n{first}\n\
         Regenerate it: `WCMPS_KEYS_WRITE=1 cargo test --test keys` (or paste the output of \
         `wcmps keys` between the lines `{}` and `{END}` of docs/cases.md)",
        BEGIN.trim_end()
    );
}
