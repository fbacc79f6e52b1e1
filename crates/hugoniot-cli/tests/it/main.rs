//! The `hugoniot` binary's integration tests, as one test binary (see the library's
//! `tests/it/main.rs`): the commands and their errors, a killed run resumed, and
//! `hugoniot validate`.

mod cli;
mod kill_resume;
mod validate;
