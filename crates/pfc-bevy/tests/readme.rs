//! The README's Bevy quick start is `examples/quick_start.rs` as it is (the example is built by
//! `cargo test` and run by `make test-bevy`), so the README cannot drift from code that runs.

/// The first ```rust block after the README's "## Bevy quick start" heading.
fn readme_block() -> String {
    let readme = include_str!("../../../README.md");
    let section = readme
        .split("## Bevy quick start")
        .nth(1)
        .expect("README.md has a \"## Bevy quick start\" section");
    let start = section.find("```rust").expect("a rust block in it");
    let body = &section[start..];
    let body = &body[body.find('\n').unwrap() + 1..];
    body[..body.find("```").unwrap()].to_string()
}

#[test]
fn the_readme_quick_start_is_the_example() {
    assert_eq!(readme_block(), include_str!("../examples/quick_start.rs"));
}
