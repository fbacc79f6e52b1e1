//! The scenario parser and validator on arbitrary bytes (read as lossy UTF-8): it must
//! return Ok or an error with a message, never panic, and what parses must echo back
//! (`to_toml`) to the same scenario. The proptest suite `crates/hugoniot/tests/
//! it/scenario_fuzz.rs` checks the same property in `cargo test`.
#![no_main]

use hugoniot::scenario::{parse, parse_unchecked, to_toml};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match parse_unchecked(&text, None) {
        Ok(l) => {
            let echo = to_toml(&l.scenario);
            let back = parse_unchecked(&echo, None)
                .unwrap_or_else(|e| panic!("the echo does not parse: {e}\n--- echo:\n{echo}"));
            assert_eq!(
                back.scenario, l.scenario,
                "the echo parses to another scenario"
            );
        }
        Err(e) => assert!(!e.to_string().trim().is_empty() && !e.message.trim().is_empty()),
    }
    if let Err(e) = parse(&text, None) {
        assert!(!e.message.trim().is_empty());
    }
});
