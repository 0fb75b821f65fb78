//! The commands: `ashlar`'s dispatch from the parsed [`Args`] to each command, one file per
//! command (`render`, `view`, `info`, `bench`, `color`, `study`), over the command line ([`cli`]), what a
//! run shares ([`session`]) and the files it writes ([`output`]).

pub mod bench;
pub mod bench_compare;
pub mod cli;
pub mod color;
pub mod info;
pub mod output;
pub mod progress;
pub mod render;
pub mod report;
pub mod session;
pub mod study;
pub mod view;

use anyhow::Result;

use crate::app::cli::{Args, Command};
use crate::app::session::Session;
use crate::error::UserError;

pub fn run(args: &Args, session: &mut Session) -> Result<()> {
    match &args.command {
        Command::Render(r) => render::run(r, session),
        Command::View(v) => crate::app::view::run(v, session),
        Command::Info(i) => crate::app::info::run(i, session),
        // Everything `color` refuses is its arguments' fault (it touches no device or file).
        Command::Color(c) => crate::app::color::run(c).map_err(|e| {
            let chain: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            UserError::Message(chain.join(": ")).into()
        }),
        Command::Bench(b) => match &b.command {
            Some(crate::app::cli::BenchSub::Compare(c)) => crate::app::bench_compare::run(c),
            None => crate::app::bench::run(b, session),
        },
        Command::Study(s) => crate::app::study::run(s, session),
    }
}
